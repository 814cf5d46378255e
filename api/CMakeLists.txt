# srblab::api — JSON <-> engine types: schemas, validation, the only unit conversions, defaults,
# error objects, engine results turned into render figures, and recorder files (WAV, FLAC) read
# through libsndfile.
file(GLOB SRBLAB_API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(srblab_api ${SRBLAB_API_SOURCES})
add_library(srblab::api ALIAS srblab_api)
target_include_directories(srblab_api
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(srblab_api
  PUBLIC srblab::engine srblab::render nlohmann_json::nlohmann_json
  PRIVATE OpenSSL::Crypto PkgConfig::SNDFILE)
