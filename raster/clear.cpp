// clear.cpp — the renderer's clears: Renderer::clear, the deferred clear's
// bookkeeping, and clearTiles, the one pass over rows of tiles that both
// Renderer::clear and a draw's pending clear (tile_pass.h) use for tiles
// that no task of a draw clears itself.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "raster/renderer.h"

namespace tessera::raster {

std::uint64_t Renderer::clearTiles(Framebuffer& fb, const TileGrid& grid, const ClearValues& values,
                                   std::span<PixelBox> dirty, const std::uint8_t* selected) {
  // The part of tile `tile` that the clear must write.
  auto boxToClear = [&](std::size_t tile) {
    const TileRect whole = grid.tileRect(tile);
    return dirty.empty() ? whole : intersect(dirty[tile], whole);
  };
  auto dirtyWhole = [&](std::size_t tile) { return boxToClear(tile) == grid.tileRect(tile); };
  auto isSelected = [&](std::size_t tile) { return selected == nullptr || selected[tile] != 0; };
  std::atomic<std::uint64_t> tilesClean{0};
  arena_.parallelFor(std::size_t(grid.tilesY()), 1, [&](std::size_t begin, std::size_t end) {
    const std::size_t tilesX = std::size_t(grid.tilesX());
    std::uint64_t clean = 0;
    for (std::size_t ty = begin; ty < end; ++ty) {
      const std::size_t row = ty * tilesX;  // the tile row's first tile
      for (std::size_t tx = 0; tx < tilesX;) {
        const std::size_t tile = row + tx;
        if (!isSelected(tile)) {
          ++tx;
          continue;
        }
        // Consecutive selected tiles dirty whole (every tile of a first
        // frame) are cleared as one rectangle.
        std::size_t last = tx;
        if (dirtyWhole(tile)) {
          while (last + 1 < tilesX && isSelected(row + last + 1) && dirtyWhole(row + last + 1)) ++last;
          const TileRect first = grid.tileRect(tile), final = grid.tileRect(row + last);
          fb.clearRectStreaming(first.x0, first.y0, final.x1, final.y1, values);
        } else if (const PixelBox box = boxToClear(tile); !box.empty()) {
          fb.clearRectStreaming(box.x0, box.y0, box.x1, box.y1, values);
        } else {
          ++clean;
        }
        if (!dirty.empty()) {
          std::fill(dirty.begin() + std::ptrdiff_t(tile), dirty.begin() + std::ptrdiff_t(row + last + 1), kEmptyBox);
        }
        tx = last + 1;
      }
    }
    tilesClean += clean;
  });
  return tilesClean.load();
}

void Renderer::clear(Framebuffer& fb, const glm::vec4& background, float depth) {
  StageTimer timer;
  const TileGrid grid(fb.width(), fb.height(), tileSize_);
  const ClearValues values{background, depth};
  // Dirty boxes (Framebuffer::dirtyBoxesForClear): where they are known for
  // these values, only each tile's box is written (clearTiles); else every
  // row, 16 per range (large enough to stream, small enough to balance),
  // which writes what boxes that are all kEverywhereBox would, in long rows.
  // Every box is empty after either.
  const bool known = clearOnlyDirtyBoxes_ && fb.dirtyBoxesKnown(tileSize_, grid.tileCount(), values);
  std::span<PixelBox> dirty;
  if (clearOnlyDirtyBoxes_) {
    dirty = fb.dirtyBoxesForClear(tileSize_, grid.tileCount(), values);
  } else {
    fb.forgetDirtyBoxes();
  }
  if (known) {
    stats_.tilesClean += clearTiles(fb, grid, values, dirty, nullptr);
  } else {
    arena_.parallelFor(std::size_t(fb.height()), 16, [&](std::size_t begin, std::size_t end) {
      fb.clearRows(int(begin), int(end), background, depth);
    });
    std::fill(dirty.begin(), dirty.end(), kEmptyBox);
  }
  fb.dropPendingClear();
  std::span<float> bounds = fb.tileDepthBounds(tileSize_, grid.tileCount());
  std::fill(bounds.begin(), bounds.end(), depthBoundOfUniform(depth));
  stats_.msClear += timer.lapMs();
}

void Renderer::clearAtNextDraw(Framebuffer& fb, const glm::vec4& background, float depth) {
  fb.setPendingClear({background, depth});
}

void Renderer::applyPendingClear(Framebuffer& fb) {
  if (const std::optional<ClearValues> pending = fb.pendingClear()) clear(fb, pending->color, pending->depth);
}

}  // namespace tessera::raster
