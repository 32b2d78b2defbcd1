# tessera_raster: the pipeline. Knows nothing of lights, scene files or images.
add_library(tessera_raster
  bin.cpp
  clear.cpp
  clip.cpp
  depth_convention.cpp
  front_end.cpp
  framebuffer.cpp
  index_validation.cpp
  isa.cpp
  parallel.cpp
  renderer.cpp
  setup.cpp
  tile_kernels.cpp
  tile_kernels_scalar.cpp
)
# Headers are included as "raster/renderer.h"; installed under include/tessera/.
target_include_directories(tessera_raster PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tessera>)
target_link_libraries(tessera_raster PUBLIC glm::glm PRIVATE TBB::tbb tessera_warnings)
# -fno-math-errno: sqrt never sets errno, so it compiles to one (vector)
# sqrt instruction instead of a libm call for negative inputs; its result is
# the same correctly rounded IEEE square root.
# -Wno-psabi: GCC notes that 32-byte vectors were passed differently before
# GCC 4.6; every part of Tessera is built by one compiler.
target_compile_options(tessera_raster PUBLIC -ffp-contract=off -fno-math-errno -Wno-psabi)
# The scalar kernels: the portable reference path, without auto-vectorization.
set_source_files_properties(tile_kernels_scalar.cpp PROPERTIES COMPILE_OPTIONS "-fno-tree-vectorize;-fno-tree-slp-vectorize")
