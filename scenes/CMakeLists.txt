# tessera_scenes: scene files, mesh loading, procedural shapes, image output,
# the render loop and its statistics.
add_library(tessera_scenes
  child_import.cpp
  cli_args.cpp
  default_scene.cpp
  import_estimate.cpp
  input_file.cpp
  json_fields.cpp
  memory_budget.cpp
  mesh_loader.cpp
  parse_camera.cpp
  parse_lights_materials.cpp
  parse_objects.cpp
  render.cpp
  depth_precision.cpp
  scene_file.cpp
  shapes.cpp
)
target_link_libraries(tessera_scenes
  PUBLIC tessera_shading tessera_image tessera_cli
  PRIVATE tessera_codec nlohmann_json::nlohmann_json assimp::assimp ZLIB::ZLIB tessera_warnings)
target_compile_definitions(tessera_scenes PRIVATE TESSERA_VERSION="${PROJECT_VERSION}")
