# tessera_raster: the pipeline. Knows nothing of lights, scene files or images.
add_library(tessera_raster
  bin.cpp
  clip.cpp
  framebuffer.cpp
  index_validation.cpp
  parallel.cpp
  pipeline.cpp
  setup.cpp
)
target_include_directories(tessera_raster PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_raster PUBLIC glm::glm PRIVATE TBB::tbb tessera_warnings)
target_compile_options(tessera_raster PUBLIC -ffp-contract=off)
