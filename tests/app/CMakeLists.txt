# tessera_app_tests: the `render` command in-process (options, exit status,
# messages, staged outputs, statistics) and the `tessera` binary end to end
# (TESSERA_CLI, run as a child process).
file(GLOB TESSERA_APP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(tessera_app_tests ${TESSERA_APP_TEST_SOURCES})
target_link_libraries(tessera_app_tests PRIVATE
  tessera_app tessera_test_support PkgConfig::OpenImageIO nlohmann_json::nlohmann_json
  GTest::gtest_main tessera_warnings)
target_compile_definitions(tessera_app_tests PRIVATE
  TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TESSERA_CLI="$<TARGET_FILE:tessera>"
  TESSERA_CODEC_MODULE="$<TARGET_FILE:tessera_image_codec>")
add_dependencies(tessera_app_tests tessera)
gtest_discover_tests(tessera_app_tests DISCOVERY_TIMEOUT 60)
