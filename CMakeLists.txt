cmake_minimum_required(VERSION 3.22)
project(Tessera VERSION 0.1.0 LANGUAGES CXX)

# Tessera: a tiled, deterministic CPU triangle rasterizer with pluggable shaders.
# Rooms (top-level directories), from the bottom up; a room includes headers
# of rooms below it only (cmake/CheckLayering.cmake, a test, checks it):
#   cli -> raster -> shading -> image -> compare -> scenes -> reference -> glsl -> suite -> app
# Targets and their one-way dependencies (arrows point at dependencies):
#   tessera (app/) -> tessera_app (the render command) -> tessera_scenes -> tessera_shading -> tessera_raster -> glm
#   tessera (CLI) -> tessera_reference (ground truth, `tessera truth`) -> tessera_scenes
#   tessera (CLI) -> tessera_compare (`tessera diff`; images only, no pipeline)
#   tessera (CLI) -> tessera_glsl (`tessera glsl`: the lighting as GLSL) -> tessera_scenes
#   tessera (CLI) -> tessera_suite (`tessera suite export`: the conformance corpus) -> tessera_glsl
#   tessera_scenes, tessera_compare -> tessera_cli (CLI11 option parsing, generated help,
#                                    UsageError; StagedFile, the all-or-nothing output files)
#   tessera_scenes, tessera_compare -> tessera_codec (image files: the loader of
#     the module libtessera_image_codec.so, dlopen'ed on first use; only that
#     module links OpenImageIO, so `tessera --version` does not load it)
#   tessera_raster uses TBB privately; only tessera_scenes and tessera_compare see
#   JSON (privately), only tessera_scenes assimp.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)  # CMAKE_INSTALL_INCLUDEDIR etc., for the install rules

# On when Tessera is the top-level project, off when another project pulls it
# in with add_subdirectory (it then wants the libraries only).
option(TESSERA_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(TESSERA_BUILD_BENCH "Build the Google Benchmark suite" ${PROJECT_IS_TOP_LEVEL})
set(TESSERA_SANITIZE "" CACHE STRING "Sanitizer set: '', 'asan-ubsan' or 'tsan'")

# Warnings and floating-point rules shared by every target (linked PRIVATE).
# -ffp-contract=off: no silent FMA contraction, so scalar and SIMD paths and
# different compilers round identically (determinism, STYLE §8). Never -ffast-math.
add_library(tessera_warnings INTERFACE)
target_compile_options(tessera_warnings INTERFACE -Wall -Wextra -Wno-psabi -ffp-contract=off -fno-math-errno)

if(TESSERA_SANITIZE STREQUAL "asan-ubsan")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(TESSERA_SANITIZE STREQUAL "tsan")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT TESSERA_SANITIZE STREQUAL "")
  message(FATAL_ERROR "TESSERA_SANITIZE must be '', 'asan-ubsan' or 'tsan'")
endif()

find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(assimp REQUIRED)
find_package(CLI11 2.1 CONFIG REQUIRED)  # libcli11-dev, header-only: the subcommands' option parsing
find_package(ZLIB REQUIRED)  # zlib1g-dev: the PNG encoder's deflate, CRC-32 and Adler-32
# Debian 12's OpenImageIOConfig.cmake names /usr/include/opencv4 and fails
# without libopencv-dev; its pkg-config file works on its own.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)

add_subdirectory(cli)
add_subdirectory(image)
add_subdirectory(raster)
add_subdirectory(shading)
add_subdirectory(scenes)
add_subdirectory(reference)
add_subdirectory(compare)
add_subdirectory(glsl)
add_subdirectory(suite)
add_subdirectory(app)
# The GPU runners (tessera-gl, tessera-vk, the minimal host), each built when
# its packages are found; before tests/, which checks for their targets.
add_subdirectory(runners)
# cmake --install: headers, libraries, the CLI and the Tessera package config
# (find_package(Tessera) gives Tessera::raster, Tessera::shading, ...).
include(cmake/TesseraPackage.cmake)
if(TESSERA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(TESSERA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Under the sanitizers, the layers whose tests wait on files and child
# processes rather than on arithmetic (the CLI and its commands, the suite
# runner, the GLSL emitter) and the test binaries of those and of the scene
# files compile at -O0, after the presets' -O1 (docs/robustness.md,
# "Sanitizers in CI", has the times). The renderer, the scene builders and
# mesh loaders, the reference, the image compare and the codec, which the
# tests run on real meshes and images, stay at -O1.
if(NOT TESSERA_SANITIZE STREQUAL "")
  foreach(target IN ITEMS tessera_cli tessera_glsl tessera_suite tessera_app tessera
                          tessera_cli_tests tessera_scenes_tests tessera_glsl_tests tessera_suite_tests
                          tessera_app_tests)
    if(TARGET ${target})
      target_compile_options(${target} PRIVATE -O0)
    endif()
  endforeach()
endif()
