# tessera_shading: the lecture's lighting model and the shader functors.
add_library(tessera_shading
  fragment_kernels.cpp
  fragment_kernels_scalar.cpp
  fragment_kernels_avx512.cpp
  fragment_kernels_fast_scalar.cpp
  fragment_kernels_fast_avx512.cpp
  lighting.cpp
  lighting_kernels.cpp
  lighting_kernels_scalar.cpp
  lighting_kernels_sse4.cpp
  lighting_kernels_avx2.cpp
  lighting_kernels_avx512.cpp
  lit_draw.cpp
  lit_draw_double.cpp
  normals.cpp
)
# The SSE4 and AVX2 fragment kernels: their own translation units in
# Release; in sanitizer builds the scalar ones
# (fragment_kernels_sanitizer_aliases.cpp says why).
if(TESSERA_SANITIZE STREQUAL "")
  target_sources(tessera_shading PRIVATE
    fragment_kernels_sse4.cpp
    fragment_kernels_avx2.cpp
    fragment_kernels_fast_sse4.cpp
    fragment_kernels_fast_avx2.cpp)
else()
  target_sources(tessera_shading PRIVATE fragment_kernels_sanitizer_aliases.cpp)
endif()
target_link_libraries(tessera_shading PUBLIC tessera_raster PRIVATE tessera_warnings)
# The scalar kernels: the portable reference path, without auto-vectorization.
set_source_files_properties(fragment_kernels_scalar.cpp fragment_kernels_fast_scalar.cpp lighting_kernels_scalar.cpp PROPERTIES COMPILE_OPTIONS "-fno-tree-vectorize;-fno-tree-slp-vectorize")
