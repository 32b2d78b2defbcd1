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
add_subdirectory(scenes)
add_subdirectory(reference)
add_subdirectory(compare)
add_subdirectory(fuzz)
add_subdirectory(glsl)
add_subdirectory(package)
