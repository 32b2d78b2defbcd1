# runners/: programs that draw a `tessera glsl` export on a GPU API and
# write the images `tessera render` writes, for cross-checks (tests/runners).
# They depend on the export format only: no Tessera header or library.
#   tessera_runner_common  what both share (common/): command line, export, image files
#   tessera-gl             desktop OpenGL 3.3 core on headless EGL (gl/)
#   tessera-vk             Vulkan 1.1, offscreen (vk/)
# Each runner is built only when its packages are found (a STATUS message
# says what is missing otherwise). Builds inside Tessera
# (add_subdirectory(runners)) or on its own:
#   cmake -S runners -B build-runners -G Ninja && ninja -C build-runners
cmake_minimum_required(VERSION 3.22)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(TesseraRunners LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# -ffp-contract=off: no FMA contraction, so that the runners' own float
# arithmetic (the depth-range premultiplies of clipFromModel) rounds the same
# with every compiler, as in Tessera's build.
set(tessera_runner_options -Wall -Wextra -ffp-contract=off)

# --- packages. Imported targets under TesseraRunners_* names, distinct from
# the main project's (its PkgConfig::OpenImageIO).
find_package(PkgConfig QUIET)
find_package(nlohmann_json 3.10 QUIET)      # nlohmann-json3-dev
if(PkgConfig_FOUND)
  # libopenimageio-dev through pkg-config: Debian 12's OpenImageIOConfig.cmake
  # names /usr/include/opencv4 and fails without libopencv-dev.
  pkg_check_modules(TesseraRunners_OIIO QUIET IMPORTED_TARGET OpenImageIO)
  pkg_check_modules(TesseraRunners_EGL QUIET IMPORTED_TARGET egl)   # libegl-dev
  # The desktop GL library without GLX (libglvnd's libOpenGL: libopengl-dev), else the legacy libGL.
  pkg_check_modules(TesseraRunners_GL QUIET IMPORTED_TARGET opengl)
  if(NOT TesseraRunners_GL_FOUND)
    pkg_check_modules(TesseraRunners_GL QUIET IMPORTED_TARGET gl)
  endif()
endif()
find_package(Vulkan QUIET)                  # libvulkan-dev
# glslang-dev: GLSL to SPIR-V in-process through glslang's C interface
# (glslang_c_interface.h). Its CMake config works on Debian 12 (glslang 12,
# static libraries). Not libshaderc: Debian 12's libshaderc.so leaves every
# glslang symbol undefined, and linking glslang 12's static libraries under it
# gives a program that crashes in shaderc_compile_into_spv (another glslang ABI).
find_package(Threads QUIET)                 # glslang::OSDependent needs Threads::Threads
find_package(glslang CONFIG QUIET)

# --- tessera_runner_common
if(NOT TesseraRunners_OIIO_FOUND OR NOT nlohmann_json_FOUND)
  message(STATUS "runners (tessera-gl, tessera-vk) not built: needs OpenImageIO (pkg-config OpenImageIO: "
                 "libopenimageio-dev) and nlohmann_json (nlohmann-json3-dev)")
  return()
endif()
add_library(tessera_runner_common STATIC
  common/runner.cpp common/export.cpp common/tessera_glsl.cpp common/image_files.cpp)
target_include_directories(tessera_runner_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})  # "common/runner.h"
target_link_libraries(tessera_runner_common
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::TesseraRunners_OIIO)
target_compile_options(tessera_runner_common PRIVATE ${tessera_runner_options})

# --- tessera-gl
if(TesseraRunners_EGL_FOUND AND TesseraRunners_GL_FOUND)
  add_executable(tessera-gl gl/tessera_gl.cpp gl/egl_context.cpp)
  target_link_libraries(tessera-gl PRIVATE tessera_runner_common
    PkgConfig::TesseraRunners_EGL PkgConfig::TesseraRunners_GL)
  target_compile_options(tessera-gl PRIVATE ${tessera_runner_options})
else()
  message(STATUS "tessera-gl not built: needs pkg-config's egl and opengl (or gl) (libegl-dev, libopengl-dev)")
endif()

# --- tessera-vk
if(Vulkan_FOUND AND glslang_FOUND AND TARGET glslang::glslang-default-resource-limits)
  add_executable(tessera-vk vk/tessera_vk.cpp vk/vk_device.cpp vk/vk_pipeline.cpp)
  target_link_libraries(tessera-vk PRIVATE tessera_runner_common Vulkan::Vulkan
    glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits)
  # {VK_STRUCTURE_TYPE_...} initializers leave the other members zero on purpose.
  target_compile_options(tessera-vk PRIVATE ${tessera_runner_options} -Wno-missing-field-initializers)
else()
  message(STATUS "tessera-vk not built: needs Vulkan (libvulkan-dev) and glslang with its C interface (glslang-dev)")
endif()

# The host written from glsl/README.md alone (runners/minimal/README.md).
add_subdirectory(minimal)
