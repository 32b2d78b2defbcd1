# runners/: programs that draw a `tessera glsl` export on a GPU API and
# write the images `tessera render` writes, for cross-checks (tests/runners).
# They depend on the export format only: no Tessera header or library.
#   tessera-gl  desktop OpenGL 3.3 core on headless EGL (runners/gl/)
# Builds inside Tessera (add_subdirectory(runners)) or on its own:
#   cmake -S runners -B build-runners -G Ninja && ninja -C build-runners
cmake_minimum_required(VERSION 3.22)
if(NOT PROJECT_NAME)
  project(TesseraRunners LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  if(NOT CMAKE_RUNTIME_OUTPUT_DIRECTORY)
    set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  endif()
endif()

find_package(PkgConfig)
find_package(nlohmann_json 3.10 QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(TesseraRunners_EGL QUIET IMPORTED_TARGET egl)
  # The desktop GL library without GLX (libglvnd's libOpenGL), else the legacy libGL.
  pkg_check_modules(TesseraRunners_GL QUIET IMPORTED_TARGET opengl)
  if(NOT TesseraRunners_GL_FOUND)
    pkg_check_modules(TesseraRunners_GL QUIET IMPORTED_TARGET gl)
  endif()
  # Debian 12's OpenImageIOConfig.cmake is broken; its pkg-config file works.
  pkg_check_modules(TesseraRunners_OIIO QUIET IMPORTED_TARGET OpenImageIO)
endif()

if(TesseraRunners_EGL_FOUND AND TesseraRunners_GL_FOUND AND TesseraRunners_OIIO_FOUND AND nlohmann_json_FOUND)
  # tessera-gl: one file; no FMA contraction, so that its float arithmetic (the
  # z' = 2z - w of a strict 3.3 host) rounds the same with every compiler.
  add_executable(tessera-gl gl/tessera_gl.cpp)
  target_link_libraries(tessera-gl PRIVATE
    PkgConfig::TesseraRunners_EGL PkgConfig::TesseraRunners_GL PkgConfig::TesseraRunners_OIIO
    nlohmann_json::nlohmann_json)
  target_compile_options(tessera-gl PRIVATE -Wall -Wextra -ffp-contract=off)
else()
  message(STATUS "tessera-gl not built: needs pkg-config's egl and opengl (or gl) "
                 "(libegl-dev, libopengl-dev), OpenImageIO (libopenimageio-dev) and nlohmann_json (nlohmann-json3-dev)")
endif()
