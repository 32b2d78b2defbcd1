# tessera_scenes: scene files, mesh loading, procedural shapes, image output;
# and the `tessera` command.
add_library(tessera_scenes
  child_import.cpp
  cli_args.cpp
  default_scene.cpp
  image_io.cpp
  import_estimate.cpp
  input_file.cpp
  memory_budget.cpp
  mesh_loader.cpp
  png_encoder.cpp
  render.cpp
  render_command.cpp
  scene_file.cpp
  shapes.cpp
)
target_link_libraries(tessera_scenes
  PUBLIC tessera_shading tessera_cli
  PRIVATE tessera_codec nlohmann_json::nlohmann_json assimp::assimp ZLIB::ZLIB tessera_warnings)
target_compile_definitions(tessera_scenes PRIVATE TESSERA_VERSION="${PROJECT_VERSION}")

add_executable(tessera main.cpp)
target_link_libraries(tessera PRIVATE tessera_scenes tessera_reference tessera_compare tessera_glsl tessera_warnings)
target_compile_definitions(tessera PRIVATE TESSERA_VERSION="${PROJECT_VERSION}")
