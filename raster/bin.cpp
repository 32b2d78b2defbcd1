#include "raster/bin.h"

#include <algorithm>

namespace tessera::raster {

namespace {

// Whether some pixel centre of [x0, x1] x [y0, y1] (inclusive pixel ranges)
// can be inside all three edges: per edge, the largest value over the
// rectangle's centres is at the corner the edge's gradient points to (an
// edge function is linear), so the tile is missed when that corner is
// already outside (value <= threshold). Exact in int64 (bound in setup.h).
// The same per-pixel predicate the rasterizer applies, so rejecting a tile
// here removes only triangles that would cover none of its pixels: the
// output is unchanged.
bool mayCover(const SetupTriangle& t, int x0, int y0, int x1, int y1) {
  for (const EdgeFunction& e : t.edge) {
    const std::int64_t x = (e.a > 0 ? x1 : x0) * kSubpixelOne + kSubpixelHalf;
    const std::int64_t y = (e.b > 0 ? y1 : y0) * kSubpixelOne + kSubpixelHalf;
    if (e.at(x, y) <= e.threshold()) return false;
  }
  return true;
}

}  // namespace

void binChunk(const TileGrid& grid, SetupChunk& chunk) {
  const std::size_t tiles = grid.tileCount();
  const int size = grid.tileSize();
  const std::size_t tilesX = std::size_t(grid.tilesX());
  // Counting sort by tile: count, prefix-sum, then place in triangle order,
  // which keeps each bin in submission order.
  chunk.binStart.assign(tiles + 1, 0);
  auto forEachTile = [&](const SetupTriangle& t, auto&& fn) {
    const int tx0 = t.minX / size, tx1 = t.maxX / size, ty0 = t.minY / size, ty1 = t.maxY / size;
    if (tx0 == tx1 && ty0 == ty1) {  // one tile: the bounding box already says it is touched
      fn(std::size_t(ty0) * tilesX + std::size_t(tx0));
      return;
    }
    for (int ty = ty0; ty <= ty1; ++ty) {
      const int y0 = std::max(t.minY, ty * size), y1 = std::min(t.maxY, ty * size + size - 1);
      for (int tx = tx0; tx <= tx1; ++tx) {
        const int x0 = std::max(t.minX, tx * size), x1 = std::min(t.maxX, tx * size + size - 1);
        if (mayCover(t, x0, y0, x1, y1)) fn(std::size_t(ty) * tilesX + std::size_t(tx));
      }
    }
  };
  for (const SetupTriangle& t : chunk.triangles) forEachTile(t, [&](std::size_t tile) { ++chunk.binStart[tile + 1]; });
  for (std::size_t i = 0; i < tiles; ++i) chunk.binStart[i + 1] += chunk.binStart[i];
  chunk.binTriangles.resize(chunk.binStart[tiles]);
  chunk.binCursor.assign(chunk.binStart.begin(), chunk.binStart.end() - 1);
  std::size_t* const cursor = chunk.binCursor.data();
  std::uint32_t* const out = chunk.binTriangles.data();
  for (std::size_t i = 0; i < chunk.triangles.size(); ++i) {
    forEachTile(chunk.triangles[i], [&](std::size_t tile) { out[cursor[tile]++] = std::uint32_t(i); });
  }
}

}  // namespace tessera::raster
