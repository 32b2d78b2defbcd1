#include "raster/bin.h"

namespace tessera::raster {

void binChunk(const TileGrid& grid, SetupChunk& chunk) {
  const std::size_t tiles = grid.tileCount();
  const int size = grid.tileSize();
  const std::size_t tilesX = std::size_t(grid.tilesX());
  // Counting sort by tile: count, prefix-sum, then place in triangle order,
  // which keeps each bin in submission order.
  chunk.binStart.assign(tiles + 1, 0);
  auto forEachTile = [&](const SetupTriangle& t, auto&& fn) {
    for (int ty = t.minY / size; ty <= t.maxY / size; ++ty) {
      for (int tx = t.minX / size; tx <= t.maxX / size; ++tx) fn(std::size_t(ty) * tilesX + std::size_t(tx));
    }
  };
  for (const SetupTriangle& t : chunk.triangles) forEachTile(t, [&](std::size_t tile) { ++chunk.binStart[tile + 1]; });
  for (std::size_t i = 0; i < tiles; ++i) chunk.binStart[i + 1] += chunk.binStart[i];
  chunk.binTriangles.resize(chunk.binStart[tiles]);
  std::vector<std::size_t> cursor(chunk.binStart.begin(), chunk.binStart.end() - 1);
  for (std::size_t i = 0; i < chunk.triangles.size(); ++i) {
    forEachTile(chunk.triangles[i], [&](std::size_t tile) { chunk.binTriangles[cursor[tile]++] = std::uint32_t(i); });
  }
}

}  // namespace tessera::raster
