# srblab::server — HTTP routes (cpp-httplib), job pool, run store (SQLite, or PostgreSQL via
# libpq), CLI, and the srblab binary. httplib's flags (-DCPPHTTPLIB_OPENSSL_SUPPORT ...) change
# Request's layout: they reach every file that includes httplib.h through PkgConfig::HTTPLIB.
file(GLOB SRBLAB_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/pages/*.cc)
list(FILTER SRBLAB_SERVER_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
# The pages' script and stylesheet, embedded into the binary (server/pages/assets.h).
file(GLOB SRBLAB_PAGE_ASSETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/assets/*.js
     ${CMAKE_CURRENT_SOURCE_DIR}/assets/*.css)
set(SRBLAB_EMBEDDED_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cc)
add_custom_command(
  OUTPUT ${SRBLAB_EMBEDDED_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${SRBLAB_EMBEDDED_ASSETS} "-DASSETS=${SRBLAB_PAGE_ASSETS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/assets/embed.cmake
  DEPENDS ${SRBLAB_PAGE_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/assets/embed.cmake
  COMMENT "Embedding the page assets"
  VERBATIM)
add_library(srblab_server ${SRBLAB_SERVER_SOURCES} ${SRBLAB_EMBEDDED_ASSETS})
add_library(srblab::server ALIAS srblab_server)
target_include_directories(srblab_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(srblab_server PRIVATE SRBLAB_VERSION="${PROJECT_VERSION}")
# Who draws: api/ turns results into render::Figure values (plain data, testable without a GL
# context) and server/ renders them, in one function (plot_png.cc), because server/ decides when
# to draw: on the first request of a plot, then cached in the run store, or once per file for
# `srblab run`. So server/ names srblab::render itself rather than relying on the PUBLIC link
# api/ needs for the Figure type in its headers. PRIVATE: no server header exposes render.
target_link_libraries(srblab_server
  PUBLIC srblab::api PkgConfig::HTTPLIB SQLite::SQLite3 Threads::Threads
  PRIVATE srblab::render PkgConfig::LIBPQ PkgConfig::BROTLIENC ZLIB::ZLIB)

add_executable(srblab main.cc)
target_link_libraries(srblab PRIVATE srblab::server)
