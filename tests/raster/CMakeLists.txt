# tessera_raster_tests: the pipeline against the reference rasterizer.
# Links tessera_raster and the support library only (no image I/O).
file(GLOB TESSERA_RASTER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER TESSERA_RASTER_TEST_SOURCES EXCLUDE REGEX "/llvmpipe_coverage_test\\.cpp$")
add_executable(tessera_raster_tests ${TESSERA_RASTER_TEST_SOURCES})
target_link_libraries(tessera_raster_tests PRIVATE tessera_raster tessera_test_support GTest::gtest_main tessera_warnings)
gtest_discover_tests(tessera_raster_tests DISCOVERY_TIMEOUT 60)

# tessera_llvmpipe_tests: coverage compared pixel for pixel with Mesa's
# llvmpipe through OSMesa; its own binary so that only it loads Mesa, and
# built only when osmesa is installed.
pkg_check_modules(OSMesa IMPORTED_TARGET osmesa)
if(OSMesa_FOUND)
  add_executable(tessera_llvmpipe_tests llvmpipe_coverage_test.cpp)
  target_link_libraries(tessera_llvmpipe_tests
    PRIVATE tessera_raster tessera_test_support PkgConfig::OSMesa GTest::gtest_main tessera_warnings)
  target_compile_definitions(tessera_llvmpipe_tests PRIVATE TESSERA_HAVE_OSMESA=1)
  gtest_discover_tests(tessera_llvmpipe_tests DISCOVERY_TIMEOUT 60)
endif()

# No fused multiply-add in the built code but the AVX2 and AVX-512 RGBA8 pack's
# exact one (raster/isa.h, raster/lanes.h: lanesPackUnorm8), and no fma call
# in the sources but that one.
find_program(TESSERA_OBJDUMP objdump)
if(TESSERA_OBJDUMP)
  add_test(NAME FusedMultiplyAddOnlyInThePackAndTheFastTier
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/no_fma.sh ${TESSERA_OBJDUMP} $<TARGET_FILE:tessera> ${PROJECT_SOURCE_DIR})
endif()
