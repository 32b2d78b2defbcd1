# tessera_glsl: `tessera glsl` — Tessera's lighting emitted as GLSL 330/450
# with its uniform values and vertex layouts. Uses scenes (the parsed Scene)
# and shading (prepareLighting, normals); nothing points back at it but the
# tessera CLI.
add_library(tessera_glsl
  emitter.cpp
  geometry_export.cpp
  uniforms_json.cpp
  glsl_command.cpp
)
target_link_libraries(tessera_glsl PUBLIC tessera_scenes PRIVATE nlohmann_json::nlohmann_json tessera_warnings)

# tessera_glsl_osmesa: the emitted 330 shaders run by Mesa's llvmpipe through
# OSMesa, for tests/glsl and bench/tessera-vs-llvmpipe. Built only when
# osmesa (libosmesa6-dev) is found and tests or benchmarks are built.
pkg_check_modules(OSMesa IMPORTED_TARGET osmesa)
if(OSMesa_FOUND AND (TESSERA_BUILD_TESTS OR TESSERA_BUILD_BENCH))
  add_library(tessera_glsl_osmesa osmesa_renderer.cpp cross_check.cpp)
  target_link_libraries(tessera_glsl_osmesa PUBLIC tessera_glsl tessera_compare PRIVATE PkgConfig::OSMesa tessera_warnings)
else()
  message(STATUS "osmesa not found (or no tests/benchmarks): tessera_glsl_osmesa, its tests and tessera-vs-llvmpipe are not built")
endif()
