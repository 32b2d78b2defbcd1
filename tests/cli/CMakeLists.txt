# tessera_cli_tests: the command-line conventions of cli/ (CLI11 glue) on a
# made-up command (parsing, generated help, top-level dispatch) and the
# staged output files; links neither OpenImageIO nor any pipeline library.
add_executable(tessera_cli_tests command_line_test.cpp dispatch_test.cpp help_test.cpp output_file_test.cpp)
target_link_libraries(tessera_cli_tests PRIVATE tessera_cli GTest::gtest_main tessera_warnings)
gtest_discover_tests(tessera_cli_tests DISCOVERY_TIMEOUT 60)
