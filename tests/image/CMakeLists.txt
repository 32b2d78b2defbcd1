# tessera_image_tests: the PNG encoder against zlib's inflate and the format's
# own checks (CRC, Adler-32, filters); links no scene or shading library.
add_executable(tessera_image_tests png_encoder_test.cpp)
target_link_libraries(tessera_image_tests PRIVATE tessera_image ZLIB::ZLIB GTest::gtest_main tessera_warnings)
gtest_discover_tests(tessera_image_tests DISCOVERY_TIMEOUT 60)
