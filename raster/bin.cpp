#include "raster/bin.h"

#include <algorithm>
#include <cstdint>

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
  // Tile column or row of a pixel coordinate (>= 0: the box is inside the
  // viewport): a shift for the power-of-two sizes (the default 64) instead
  // of four integer divisions per triangle.
  const bool powerOfTwo = (size & (size - 1)) == 0;
  int shift = 0;
  while ((1 << shift) < size) ++shift;
  auto tileOf = [&](int v) { return powerOfTwo ? v >> shift : v / size; };
  // The tiles of triangle t that may be covered, in row order.
  auto forEachTile = [&](const SetupTriangle& t, int tx0, int tx1, int ty0, int ty1, auto&& fn) {
    for (int ty = ty0; ty <= ty1; ++ty) {
      const int y0 = std::max(t.minY, ty * size), y1 = std::min(t.maxY, ty * size + size - 1);
      for (int tx = tx0; tx <= tx1; ++tx) {
        const int x0 = std::max(t.minX, tx * size), x1 = std::min(t.maxX, tx * size + size - 1);
        if (mayCover(t, x0, y0, x1, y1)) fn(std::size_t(ty) * tilesX + std::size_t(tx));
      }
    }
  };
  // Counting sort by tile: count, prefix-sum, then place in triangle order,
  // which keeps each bin in submission order. A triangle whose box lies in
  // one tile (the bounding box already says it is touched; most of a dense
  // mesh's) is noted in binSingleTile by the first pass, so that the second
  // reads 4 bytes for it instead of its 104-byte record again.
  const std::size_t count = chunk.triangles.size();
  chunk.binStart.assign(tiles + 1, 0);
  chunk.binSingleTile.resize(count);
  std::size_t* const start = chunk.binStart.data();
  std::uint32_t* const single = chunk.binSingleTile.data();
  for (std::size_t i = 0; i < count; ++i) {
    const SetupTriangle& t = chunk.triangles[i];
    const int tx0 = tileOf(t.minX), tx1 = tileOf(t.maxX), ty0 = tileOf(t.minY), ty1 = tileOf(t.maxY);
    if (tx0 == tx1 && ty0 == ty1) {
      const std::size_t tile = std::size_t(ty0) * tilesX + std::size_t(tx0);
      single[i] = std::uint32_t(tile);
      ++start[tile + 1];
    } else {
      single[i] = SetupChunk::kSeveralTiles;
      forEachTile(t, tx0, tx1, ty0, ty1, [&](std::size_t tile) { ++start[tile + 1]; });
    }
  }
  for (std::size_t i = 0; i < tiles; ++i) start[i + 1] += start[i];
  chunk.binTriangles.resize(start[tiles]);
  chunk.binCursor.assign(chunk.binStart.begin(), chunk.binStart.end() - 1);
  std::size_t* const cursor = chunk.binCursor.data();
  std::uint32_t* const out = chunk.binTriangles.data();
  for (std::size_t i = 0; i < count; ++i) {
    if (single[i] != SetupChunk::kSeveralTiles) {
      out[cursor[single[i]]++] = std::uint32_t(i);
      continue;
    }
    const SetupTriangle& t = chunk.triangles[i];
    forEachTile(t, tileOf(t.minX), tileOf(t.maxX), tileOf(t.minY), tileOf(t.maxY),
                [&](std::size_t tile) { out[cursor[tile]++] = std::uint32_t(i); });
  }
}

}  // namespace tessera::raster
