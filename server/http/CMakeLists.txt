# srblab::http — the HTTP front (cpp-httplib): the connection gate (gate/), framing, compression,
# the route table and its handlers, OpenAPI, metrics, Server-Timing and plot PNGs. It uses the
# jobs (and through them the store) and the pages. httplib's flags (-DCPPHTTPLIB_OPENSSL_SUPPORT
# ...) change Request's layout: they reach every file that includes httplib.h through
# PkgConfig::HTTPLIB, which is PUBLIC here and named by no room below.
#
# Who draws: api/ turns results into render::Figure values (plain data, testable without a GL
# context) and http/ renders them, in one file (plot_png.cc), because it decides when to draw:
# on the first request of a plot (then cached in the run store through the RunService, which is
# given RenderPlotPng), or once per file for `srblab run`. PRIVATE: no http header exposes render.
file(GLOB SRBLAB_HTTP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/gate/*.cc)
add_library(srblab_http ${SRBLAB_HTTP_SOURCES})
add_library(srblab::http ALIAS srblab_http)
target_include_directories(srblab_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(srblab_http PRIVATE SRBLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(srblab_http
  PUBLIC srblab::jobs srblab::web srblab::api PkgConfig::HTTPLIB Threads::Threads
  PRIVATE srblab::render PkgConfig::BROTLIENC ZLIB::ZLIB)
