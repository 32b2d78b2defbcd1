# app/: the top room, the `tessera` executable. tessera_app holds the
# `render` command (option parsing and the wiring of scenes/ into a render);
# main.cpp lists every subcommand for cli::dispatch. Every other room lies
# below this one (cmake/CheckLayering.cmake); nothing links tessera_app but
# the executable and its tests.
add_library(tessera_app info_command.cpp render_command.cpp)
target_link_libraries(tessera_app PUBLIC tessera_scenes tessera_cli PRIVATE nlohmann_json::nlohmann_json tessera_warnings)

add_executable(tessera main.cpp)
target_link_libraries(tessera PRIVATE tessera_app tessera_reference tessera_compare tessera_glsl tessera_suite tessera_warnings)
target_compile_definitions(tessera PRIVATE TESSERA_VERSION="${PROJECT_VERSION}")
