# srblab_bench: one Google Benchmark executable; each *_bench.cc adds its BM_ cases.
file(GLOB SRBLAB_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
if(SRBLAB_BENCH_SOURCES)
  add_executable(srblab_bench ${SRBLAB_BENCH_SOURCES})
  target_link_libraries(srblab_bench PRIVATE srblab::engine srblab::render srblab::api
    srblab::http PkgConfig::FFTW3 benchmark::benchmark_main)
  # The request-path benchmark times the server's private stored-result form.
  target_include_directories(srblab_bench PRIVATE ${PROJECT_SOURCE_DIR}/server/store
  ${PROJECT_SOURCE_DIR}/server/http)
  # The diagnosis benchmark reads a measured record from tests/testdata/measured.
  target_compile_definitions(srblab_bench PRIVATE SRBLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The diagnosis on every shipped measured record (tests/testdata/measured/records.csv): the
# confusion matrix of docs/DIAGNOSIS.md. Not a Google Benchmark: one pass, a table.
add_executable(srblab_diagnose_records ${CMAKE_CURRENT_SOURCE_DIR}/diagnose_records.cc)
target_link_libraries(srblab_diagnose_records PRIVATE srblab::engine PkgConfig::SNDFILE)
target_compile_definitions(srblab_diagnose_records PRIVATE
  SRBLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
