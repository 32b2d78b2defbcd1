# tessera_cli: the command-line conventions of every `tessera` subcommand
# (CLI11 glue, UsageError, generated help, the top-level dispatch) and of
# their output files (StagedFile: all-or-nothing writes; findPathConflict). Depends on CLI11 only; used by the rooms that
# have a command (scenes, reference, compare, glsl), never by raster or
# shading.
add_library(tessera_cli command_line.cpp dispatch.cpp help.cpp output_file.cpp)
target_include_directories(tessera_cli PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tessera>)
target_link_libraries(tessera_cli PUBLIC CLI11::CLI11 PRIVATE tessera_warnings)
