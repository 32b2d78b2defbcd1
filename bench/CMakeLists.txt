# Google Benchmark suites of the pipeline stages.
file(GLOB TESSERA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
# shading_floor_bench.cpp is its own target (below), with its own flags.
list(REMOVE_ITEM TESSERA_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/shading_floor_bench.cpp)
add_executable(tessera-bench ${TESSERA_BENCH_SOURCES})
target_link_libraries(tessera-bench PRIVATE tessera_scenes benchmark::benchmark_main tessera_warnings)
target_compile_definitions(tessera-bench PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# tessera-vs-llvmpipe: the side-by-side benchmark against Mesa llvmpipe
# (OSMesa, the emitted GLSL shaders); built when osmesa is found.
if(TARGET tessera_glsl_osmesa)
  add_executable(tessera-vs-llvmpipe tessera_vs_llvmpipe.cpp vs_llvmpipe_report.cpp)
  target_link_libraries(tessera-vs-llvmpipe PRIVATE tessera_glsl_osmesa tessera_warnings)
  # Its --math option (tests/bench/vs_llvmpipe_options_test.sh: a bad value,
  # the columns of each choice, header and row in step, the fast-vs-exact
  # count against idiff on `tessera render` PNGs); no timing is asserted.
  if(TESSERA_BUILD_TESTS)
    add_test(NAME bench.vs_llvmpipe_options
             COMMAND ${PROJECT_SOURCE_DIR}/tests/bench/vs_llvmpipe_options_test.sh $<TARGET_FILE:tessera-vs-llvmpipe>
                     $<TARGET_FILE:tessera> ${PROJECT_SOURCE_DIR}/bench/scenes/fullscreen-phong-1080p.json)
    set_tests_properties(bench.vs_llvmpipe_options PROPERTIES TIMEOUT 120)
  endif()
  # llvmpipe-accuracy: llvmpipe's curve for docs/accuracy (the sweep of
  # `tessera accuracy`, rendered through OSMesa, against the ground truth).
  add_executable(llvmpipe-accuracy llvmpipe_accuracy.cpp)
  target_link_libraries(llvmpipe-accuracy PRIVATE tessera_glsl_osmesa tessera_reference tessera_compare tessera_warnings)
endif()

# tessera_shading_floor_bench: the shading floor (bench/shading_floor_bench.cpp), the lecture's
# Blinn-Phong equation over a 1080p screen of arrays with nothing else paid. Fast-math, this CPU's
# instruction set and libmvec's vector powf on purpose: an upper bound on shading speed, not the
# reference math, so it links no Tessera library and not tessera_warnings (-ffp-contract=off).
find_package(Threads REQUIRED)
add_executable(tessera_shading_floor_bench shading_floor_bench.cpp)
target_compile_options(tessera_shading_floor_bench PRIVATE -O3 -march=native -ffast-math -fopenmp-simd -Wall -Wextra)
target_link_libraries(tessera_shading_floor_bench PRIVATE benchmark::benchmark mvec Threads::Threads)
