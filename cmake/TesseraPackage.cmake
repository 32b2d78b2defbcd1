# TesseraPackage.cmake — Tessera as a library: the namespaced targets, the
# install rules and the package config that find_package(Tessera) reads.
#
#   cmake --install build --prefix P   puts
#     P/include/tessera/<room>/*.h      headers, included as "raster/renderer.h"
#                                       (P/include/tessera is the targets' include directory)
#     P/lib/libtessera_<room>.a         static libraries
#     P/lib/tessera/libtessera_image_codec.so   the image module (OpenImageIO), dlopen'ed on
#                                       first use (image/image_codec.h says where it is looked for)
#     P/bin/tessera                     the command-line tool (Tessera::tessera)
#     P/lib/cmake/Tessera/              TesseraConfig.cmake, its version file, the export
#
# Targets, in- and outside the build tree (Tessera::x is an ALIAS of tessera_x here):
#   Tessera::raster     the pipeline and the shader contract; glm (public), oneTBB (private)
#   Tessera::shading    the lecture's lighting and the built-in shader paths; -> raster
#   Tessera::codec      the image module's loader (internal); its users' executables
#                       get P/lib/tessera in their RUNPATH, so that the module is found
#   Tessera::scenes     scene files, meshes, shapes, image I/O; -> shading; codec,
#                       assimp and nlohmann_json privately
#   Tessera::cli        the command line (CLI11) and StagedFile (all-or-nothing outputs)
#   Tessera::compare    image comparison (`tessera diff`); -> cli; codec, nlohmann_json privately
#   Tessera::reference  the analytic ground truth (`tessera truth`); -> scenes, compare
#   Tessera::glsl       the lighting as GLSL (`tessera glsl`); -> scenes
# Which headers are API and which are internal: docs/api.md.
# Not installed: tessera_glsl_osmesa (a test and benchmark helper), the tests,
# the benchmarks and the test support library.

include(CMakePackageConfigHelpers)

# Position-independent code for the installed static libraries, so that a
# consumer can link them into a shared library of its own (a plugin, a
# Python module); InstalledPackageBuildsTheExample builds one. Debian's GCC
# compiles PIE (-fPIE) by default already, so -fPIC only adds symbol
# interposition; measured on the bunny's raster stage (1080p, Phong, 2
# threads, loaded machine): 55.0 against 53.7 ms, about 2.5 %, and no
# difference in the whole frame (docs/performance.md, "Build options").
# TESSERA_PIC=OFF drops it for a build that only runs the tessera command.
option(TESSERA_PIC "Build the installed static libraries as position-independent code (-fPIC)" ON)
set(TESSERA_LIBRARIES tessera_raster tessera_shading tessera_cli tessera_codec tessera_image tessera_scenes tessera_compare tessera_reference tessera_glsl)
foreach(library IN LISTS TESSERA_LIBRARIES)
  string(REPLACE "tessera_" "" name ${library})
  set_target_properties(${library} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ${TESSERA_PIC})
  add_library(Tessera::${name} ALIAS ${library})
endforeach()
add_executable(Tessera::tessera ALIAS tessera)
# The shared warning flags are linked PRIVATE everywhere; a static library's
# private dependencies still appear (as $<LINK_ONLY:...>, which carries no
# compile options and links nothing) in its exported interface, so the
# interface target must be exported too. It is internal.
set_target_properties(tessera_warnings PROPERTIES EXPORT_NAME internal_warnings)

set(TESSERA_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/Tessera)

install(TARGETS ${TESSERA_LIBRARIES} tessera_warnings tessera
  EXPORT TesseraTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# An executable outside this build that links Tessera::scenes or
# Tessera::compare finds the image module through its RUNPATH (the loader's
# last candidate, dlopen by bare name); $<INSTALL_PREFIX> is the prefix the
# package is found at, so a relocated install works too.
target_link_options(tessera_codec INTERFACE
  "$<INSTALL_INTERFACE:LINKER:-rpath,$<INSTALL_PREFIX>/${CMAKE_INSTALL_LIBDIR}/tessera>")

# Every header of the installed rooms, in its room's directory, so the
# installed tree includes exactly as the source tree does. Left out: headers
# of targets that are not installed.
install(DIRECTORY
    ${PROJECT_SOURCE_DIR}/raster ${PROJECT_SOURCE_DIR}/shading ${PROJECT_SOURCE_DIR}/scenes
    ${PROJECT_SOURCE_DIR}/compare ${PROJECT_SOURCE_DIR}/reference ${PROJECT_SOURCE_DIR}/glsl
    ${PROJECT_SOURCE_DIR}/cli ${PROJECT_SOURCE_DIR}/image
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tessera
  FILES_MATCHING PATTERN "*.h"
  PATTERN "osmesa_renderer.h" EXCLUDE
  PATTERN "cross_check.h" EXCLUDE)

install(EXPORT TesseraTargets NAMESPACE Tessera:: DESTINATION ${TESSERA_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/TesseraConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/TesseraConfig.cmake
  INSTALL_DESTINATION ${TESSERA_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/TesseraConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/TesseraConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/TesseraConfigVersion.cmake
  DESTINATION ${TESSERA_INSTALL_CMAKEDIR})
