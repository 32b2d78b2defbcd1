// draw.h — the definitions of Renderer's draw templates (renderer.h
// declares them): include this header where a draw is called. By stage:
// front_end.h (validation, batches, assembly, clipping, setup, binning),
// vertex_stage.h, tile_pass.h (and the back end it calls).
#pragma once

#include "raster/front_end.h"
#include "raster/renderer.h"
#include "raster/tile_pass.h"
#include "raster/vertex_stage.h"
