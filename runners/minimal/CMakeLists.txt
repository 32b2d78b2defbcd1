# minimal_gl_host: a tessera glsl export drawn with headless EGL + OpenGL 4.5 core (README.md).
# Standalone: cmake -S runners/minimal -B build-minimal && cmake --build build-minimal
# or add_subdirectory(runners/minimal) from a parent project.
cmake_minimum_required(VERSION 3.16)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(tessera_minimal_gl_host LANGUAGES CXX)
endif()

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(TESSERA_MINIMAL_GL QUIET IMPORTED_TARGET egl opengl)
endif()
if(NOT TESSERA_MINIMAL_GL_FOUND)
  message(STATUS "minimal_gl_host: skipped (pkg-config finds no egl and opengl)")
  return()
endif()
find_package(nlohmann_json 3 QUIET)
if(NOT nlohmann_json_FOUND)
  message(STATUS "minimal_gl_host: skipped (no nlohmann_json, Debian nlohmann-json3-dev)")
  return()
endif()

add_executable(minimal_gl_host minimal_gl_host.cpp)
target_compile_features(minimal_gl_host PRIVATE cxx_std_20)
target_link_libraries(minimal_gl_host PRIVATE PkgConfig::TESSERA_MINIMAL_GL nlohmann_json::nlohmann_json)
