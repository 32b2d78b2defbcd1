# tessera_glsl_tests: the GLSL emitter by hand-checked properties, the
# `tessera glsl` command, and (when glslangValidator is installed, Debian's
# glslang-tools) every reference scene's emitted shaders validated.
add_executable(tessera_glsl_tests emitter_test.cpp geometry_export_test.cpp glsl_command_test.cpp)
target_link_libraries(tessera_glsl_tests PRIVATE
  tessera_glsl tessera_test_support nlohmann_json::nlohmann_json GTest::gtest_main tessera_warnings)
find_program(TESSERA_GLSLANG_VALIDATOR glslangValidator)
target_compile_definitions(tessera_glsl_tests PRIVATE
  TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TESSERA_CLI="$<TARGET_FILE:tessera>"
  TESSERA_GLSLANG_VALIDATOR="$<$<BOOL:${TESSERA_GLSLANG_VALIDATOR}>:${TESSERA_GLSLANG_VALIDATOR}>")
add_dependencies(tessera_glsl_tests tessera)
gtest_discover_tests(tessera_glsl_tests DISCOVERY_TIMEOUT 60)

# tessera_glsl_llvmpipe_tests: every reference scene rendered by OSMesa /
# llvmpipe with the emitted GLSL 330 shaders and by Tessera, compared.
# Its own binary so that only it loads Mesa; built when osmesa is found.
if(TARGET tessera_glsl_osmesa)
  add_executable(tessera_glsl_llvmpipe_tests llvmpipe_cross_check_test.cpp)
  target_link_libraries(tessera_glsl_llvmpipe_tests PRIVATE
    tessera_glsl_osmesa GTest::gtest_main tessera_warnings)
  target_compile_definitions(tessera_glsl_llvmpipe_tests PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(tessera_glsl_llvmpipe_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
