# tessera_test_support: oracles and helpers shared by the test binaries — the
# double-precision reference rasterizer, the raster harness, test shaders and
# the per-test temporary directory. Needs only tessera_raster (and glm).
add_library(tessera_test_support STATIC reference_raster.cpp)
target_include_directories(tessera_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_test_support PUBLIC tessera_raster PRIVATE tessera_warnings)
