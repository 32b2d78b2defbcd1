# tessera_reference_tests: the ground-truth renderer against hand-computed
# pixels and against Tessera's own rasterizer (a second implementation).
add_executable(tessera_reference_tests
  accuracy_command_test.cpp
  depth_convention_truth_test.cpp
  sliver_truth_test.cpp
  stiff_truth_test.cpp
  intersect_test.cpp
  truth_command_test.cpp
  truth_pixels_test.cpp
  truth_vs_raster_test.cpp
)
target_include_directories(tessera_reference_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_reference_tests PRIVATE tessera_reference tessera_scenes GTest::gtest_main tessera_warnings)
target_compile_definitions(tessera_reference_tests PRIVATE TESSERA_CLI="$<TARGET_FILE:tessera>")
add_dependencies(tessera_reference_tests tessera)
gtest_discover_tests(tessera_reference_tests DISCOVERY_TIMEOUT 60)
