// bin.h — the screen-tile grid and binning: which setup triangles of a chunk
// touch which tile, kept in submission order per tile (llvmpipe's cmd_bin
// idea, stored as one compressed array per chunk instead of lists).
// A triangle is binned into every tile its pixel bounding box overlaps
// unless the tile's pixel centres (within the box) all lie outside one of
// its edges (tested at the tile's corners, for long thin and large
// triangles). Does not: rasterize.
#pragma once

#include <cstddef>

#include "raster/pixel_box.h"
#include "raster/setup.h"

namespace tessera::raster {

// A tile's pixels [x0, x1) x [y0, y1).
using TileRect = PixelBox;

class TileGrid {
 public:
  // tileSize must be a positive multiple of kLanes (checked by Renderer).
  TileGrid(int width, int height, int tileSize)
      : width_(width), height_(height), tileSize_(tileSize),
        tilesX_((width + tileSize - 1) / tileSize), tilesY_((height + tileSize - 1) / tileSize) {}

  std::size_t tileCount() const { return std::size_t(tilesX_) * std::size_t(tilesY_); }
  int tilesX() const { return tilesX_; }
  int tilesY() const { return tilesY_; }
  int tileSize() const { return tileSize_; }
  TileRect tileRect(std::size_t tile) const {
    const int tx = int(tile % std::size_t(tilesX_)), ty = int(tile / std::size_t(tilesX_));
    const int x0 = tx * tileSize_, y0 = ty * tileSize_;
    return {x0, y0, x0 + tileSize_ < width_ ? x0 + tileSize_ : width_, y0 + tileSize_ < height_ ? y0 + tileSize_ : height_};
  }

 private:
  int width_, height_, tileSize_, tilesX_, tilesY_;
};

// Fills chunk.binStart / chunk.binTriangles from chunk.triangles.
void binChunk(const TileGrid& grid, SetupChunk& chunk);

}  // namespace tessera::raster
