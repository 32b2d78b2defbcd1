# A program outside Tessera's build that uses the installed package:
#   cmake --install build --prefix /tmp/tessera
#   cmake -S examples -B build-example -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=/tmp/tessera && cmake --build build-example
#   build-example/tessera-example-normals normals.png
cmake_minimum_required(VERSION 3.22)
project(TesseraExample LANGUAGES CXX)

# scenes for the procedural sphere and the PNG writer; it brings shading and raster.
find_package(Tessera 0.1 REQUIRED COMPONENTS scenes)

add_executable(tessera-example-normals normals.cpp)
target_compile_features(tessera-example-normals PRIVATE cxx_std_20)
target_compile_options(tessera-example-normals PRIVATE -Wall -Wextra)
target_link_libraries(tessera-example-normals PRIVATE Tessera::scenes)
