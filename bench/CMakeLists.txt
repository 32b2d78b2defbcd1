# Google Benchmark suites of the pipeline stages.
file(GLOB TESSERA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_executable(tessera-bench ${TESSERA_BENCH_SOURCES})
target_link_libraries(tessera-bench PRIVATE tessera_scenes benchmark::benchmark_main tessera_warnings)
target_compile_definitions(tessera-bench PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
