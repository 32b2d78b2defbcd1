# tessera_shading_tests: the lighting model, normals and the shading paths,
# against lighting_reference.h. Links tessera_shading only (no image I/O).
file(GLOB TESSERA_SHADING_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(tessera_shading_tests ${TESSERA_SHADING_TEST_SOURCES})
target_link_libraries(tessera_shading_tests
  PRIVATE tessera_shading tessera_test_support GTest::gtest_main tessera_warnings)
gtest_discover_tests(tessera_shading_tests DISCOVERY_TIMEOUT 60)
