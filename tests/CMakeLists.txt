# Test binaries per layer, so that a layer's tests link only what the layer
# needs (raster and shading tests link neither OpenImageIO, assimp, JSON nor
# OSMesa). Each directory has its own CMakeLists.txt; add a new test binary
# with add_subdirectory below. Test files mirror the source tree
# (tests/raster/setup_test.cpp pins raster/setup.cpp).
include(GoogleTest)

add_subdirectory(support)
add_subdirectory(cli)
add_subdirectory(raster)
add_subdirectory(shading)
add_subdirectory(image)
add_subdirectory(scenes)
add_subdirectory(reference)
add_subdirectory(compare)
add_subdirectory(fuzz)
add_subdirectory(glsl)
add_subdirectory(suite)
add_subdirectory(app)
add_subdirectory(runners)
add_subdirectory(package)

# The room order (cmake/CheckLayering.cmake): every #include points down it,
# and a planted upward include (raster/ including scenes/) is caught.
add_test(NAME layering.includes_point_down
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayering.cmake)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/planted_upward_include.h "#include \"scenes/scene.h\"\n")
add_test(NAME layering.planted_upward_include_fails
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DEXTRA_FILE=${CMAKE_CURRENT_BINARY_DIR}/planted_upward_include.h -DEXTRA_ROOM=raster
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayering.cmake)
set_tests_properties(layering.planted_upward_include_fails PROPERTIES
                     PASS_REGULAR_EXPRESSION "planted_upward_include.h: \"scenes/scene.h\"")
