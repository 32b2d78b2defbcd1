# tessera-vk: a Vulkan runner for `tessera glsl` exports (runners/vk/README.md).
# Depends on the export format only: no Tessera header or library. Builds on
# its own (cmake -S runners/vk) or as runners/'s add_subdirectory(vk); skipped,
# with a message, when a dependency is missing.
cmake_minimum_required(VERSION 3.22)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(TesseraVk LANGUAGES CXX)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
endif()

find_package(Vulkan QUIET)                  # libvulkan-dev
find_package(nlohmann_json 3 QUIET)         # nlohmann-json3-dev
# glslang-dev: GLSL to SPIR-V in-process through glslang's C interface
# (glslang_c_interface.h). Its CMake config works on Debian 12 (glslang 12,
# static libraries). Not libshaderc: Debian 12's libshaderc.so leaves every
# glslang symbol undefined, and linking glslang 12's static libraries under it
# gives a program that crashes in shaderc_compile_into_spv (another glslang ABI).
find_package(Threads QUIET)                 # glslang::OSDependent needs Threads::Threads
find_package(glslang CONFIG QUIET)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  # libopenimageio-dev: pkg-config, as Debian 12's OpenImageIOConfig.cmake
  # names /usr/include/opencv4 and fails without libopencv-dev.
  pkg_check_modules(TesseraVkOIIO QUIET IMPORTED_TARGET OpenImageIO)
endif()

set(_tessera_vk_missing "")
if(NOT Vulkan_FOUND)
  list(APPEND _tessera_vk_missing "Vulkan (libvulkan-dev)")
endif()
if(NOT glslang_FOUND OR NOT TARGET glslang::glslang-default-resource-limits)
  list(APPEND _tessera_vk_missing "glslang with its C interface (glslang-dev)")
endif()
if(NOT TesseraVkOIIO_FOUND)
  list(APPEND _tessera_vk_missing "OpenImageIO (pkg-config OpenImageIO: libopenimageio-dev)")
endif()
if(NOT nlohmann_json_FOUND)
  list(APPEND _tessera_vk_missing "nlohmann_json (nlohmann-json3-dev)")
endif()
if(_tessera_vk_missing)
  list(JOIN _tessera_vk_missing ", " _tessera_vk_missing)
  message(STATUS "tessera-vk not built: not found: ${_tessera_vk_missing}")
  return()
endif()

add_executable(tessera-vk tessera_vk.cpp)
target_compile_features(tessera-vk PRIVATE cxx_std_20)
set_target_properties(tessera-vk PROPERTIES CXX_EXTENSIONS OFF
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# {VK_STRUCTURE_TYPE_...} initializers leave the other members zero on purpose.
# -ffp-contract=off: no FMA contraction of the depth-range premultiply (as Tessera's own build).
target_compile_options(tessera-vk PRIVATE -Wall -Wextra -Wno-missing-field-initializers -ffp-contract=off)
target_link_libraries(tessera-vk PRIVATE Vulkan::Vulkan glslang::glslang glslang::SPIRV
                      glslang::glslang-default-resource-limits PkgConfig::TesseraVkOIIO
                      nlohmann_json::nlohmann_json)
