# tessera_scenes_tests: scene files, mesh loading, shapes, image I/O and the
# render loop (some run the `tessera` binary, TESSERA_CLI).
file(GLOB TESSERA_SCENES_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(tessera_scenes_tests ${TESSERA_SCENES_TEST_SOURCES})
target_link_libraries(tessera_scenes_tests PRIVATE
  tessera_scenes tessera_test_support PkgConfig::OpenImageIO nlohmann_json::nlohmann_json ZLIB::ZLIB
  GTest::gtest_main tessera_warnings)
target_compile_definitions(tessera_scenes_tests PRIVATE
  TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TESSERA_CLI="$<TARGET_FILE:tessera>"
  TESSERA_CODEC_MODULE="$<TARGET_FILE:tessera_image_codec>")
add_dependencies(tessera_scenes_tests tessera)
gtest_discover_tests(tessera_scenes_tests DISCOVERY_TIMEOUT 60)
