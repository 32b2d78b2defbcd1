# tessera_tests: one GoogleTest binary for raster/, shading/ and scenes/; test files
# mirror the source tree (tests/raster/…). tests/compare/ builds its own binary.
file(GLOB_RECURSE TESSERA_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
list(FILTER TESSERA_TEST_SOURCES EXCLUDE REGEX "/compare/")  # tessera_compare_tests, below
add_executable(tessera_tests ${TESSERA_TEST_SOURCES})
target_include_directories(tessera_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_tests PRIVATE tessera_scenes PkgConfig::OpenImageIO nlohmann_json::nlohmann_json TBB::tbb GTest::gtest_main tessera_warnings)
target_compile_definitions(tessera_tests PRIVATE
  TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TESSERA_CLI="$<TARGET_FILE:tessera>")
add_dependencies(tessera_tests tessera)

# OSMesa (Mesa's llvmpipe) for coverage comparison, when installed.
pkg_check_modules(OSMesa IMPORTED_TARGET osmesa)
if(OSMesa_FOUND)
  target_link_libraries(tessera_tests PRIVATE PkgConfig::OSMesa)
  target_compile_definitions(tessera_tests PRIVATE TESSERA_HAVE_OSMESA=1)
endif()

include(GoogleTest)
gtest_discover_tests(tessera_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(compare)
