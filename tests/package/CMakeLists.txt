# InstalledPackageBuildsTheExample: Tessera as a library, end to end.
# cmake --install of this build into a temporary prefix, then examples/
# configured against it with CMAKE_PREFIX_PATH, built, run, and its image
# checked pixel by pixel against the exact sphere (check_example_image.cpp);
# with TESSERA_PIC (the default), also a shared library linking the installed
# static libraries, and a program using it.
# Needs the whole build (the install takes every installed target).
# Not under the sanitizer presets: their libraries need the sanitizer
# runtimes, which the example is not built with (nothing here is about memory).
if(TESSERA_SANITIZE STREQUAL "")
  add_executable(tessera_example_image_check check_example_image.cpp)
  target_link_libraries(tessera_example_image_check PRIVATE tessera_scenes tessera_warnings)
  add_test(NAME InstalledPackageBuildsTheExample
           COMMAND ${CMAKE_COMMAND}
                   -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/installed-package
                   -DGENERATOR=${CMAKE_GENERATOR}
                   -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                   -DCXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                   -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                   -DCHECKER=$<TARGET_FILE:tessera_example_image_check>
                   -DPIC=${TESSERA_PIC}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/installed_package_test.cmake)
  # Configure + two compiles + links: ~60 s on an idle core.
  set_tests_properties(InstalledPackageBuildsTheExample PROPERTIES TIMEOUT 600)
endif()
