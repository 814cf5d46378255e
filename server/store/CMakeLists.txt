# srblab::store — the run-store interface (srblab/store/run_store.h), its SQLite and PostgreSQL
# (libpq) backends and the stored form of results. No HTTP: nothing here links httplib, and its
# tests (tests/store) build without it.
file(GLOB SRBLAB_STORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(srblab_store ${SRBLAB_STORE_SOURCES})
add_library(srblab::store ALIAS srblab_store)
target_include_directories(srblab_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(srblab_store
  PUBLIC srblab::api SQLite::SQLite3 Threads::Threads
  PRIVATE PkgConfig::LIBPQ)
