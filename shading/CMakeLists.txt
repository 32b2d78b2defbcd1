# tessera_shading: the lecture's lighting model and the shader functors.
add_library(tessera_shading
  lighting.cpp
  lit_draw.cpp
  normals.cpp
)
target_link_libraries(tessera_shading PUBLIC tessera_raster PRIVATE tessera_warnings)
