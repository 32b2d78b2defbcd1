#include "raster/pipeline.h"

#include <atomic>

namespace tessera::raster {

Renderer::Renderer(RenderOptions options)
    : arena_(options.threads),
      tileSize_(options.tileSize),
      chunksPerBatch_(options.chunksPerBatch),
      tileDepthBounds_(options.tileDepthBounds),
      clearOnlyDirtyBoxes_(options.clearOnlyDirtyBoxes),
      isa_(options.isa.value_or(defaultIsa())) {
  if (!cpuSupports(isa_)) {
    throw std::invalid_argument("this CPU does not support the " + std::string(isaName(isa_)) + " instruction set");
  }
  if (options.tileSize < kLanes || options.tileSize > 1024 || options.tileSize % kLanes != 0) {
    throw std::invalid_argument("tile size " + std::to_string(options.tileSize) + " must be a multiple of " +
                                std::to_string(kLanes) + " in " + std::to_string(kLanes) + "..1024");
  }
  if (options.chunksPerBatch < 1 || options.chunksPerBatch > kMaxChunksPerBatch) {
    throw std::invalid_argument("chunks per batch " + std::to_string(options.chunksPerBatch) + " must be in 1.." +
                                std::to_string(kMaxChunksPerBatch));
  }
}

void Renderer::clear(Framebuffer& fb, const glm::vec4& background, float depth) {
  StageTimer timer;
  const TileGrid grid(fb.width(), fb.height(), tileSize_);
  // Dirty boxes (Framebuffer::dirtyBoxesForClear): where they are known for
  // these values, only each tile's box is written, one task per tile row;
  // else every row, 16 per range (large enough to stream, small enough to
  // balance), which writes what boxes that are all kEverywhereBox would, in
  // long rows. Every box is empty after either.
  const bool known = clearOnlyDirtyBoxes_ && fb.dirtyBoxesKnown(tileSize_, grid.tileCount(), {background, depth});
  std::span<PixelBox> dirty;
  if (clearOnlyDirtyBoxes_) {
    dirty = fb.dirtyBoxesForClear(tileSize_, grid.tileCount(), {background, depth});
  } else {
    fb.forgetDirtyBoxes();
  }
  if (known) {
    std::atomic<std::uint64_t> tilesClean{0};
    arena_.parallelFor(std::size_t(grid.tilesY()), 1, [&](std::size_t begin, std::size_t end) {
      std::uint64_t clean = 0;
      for (std::size_t tile = begin * std::size_t(grid.tilesX()); tile < end * std::size_t(grid.tilesX()); ++tile) {
        const PixelBox box = intersect(dirty[tile], grid.tileRect(tile));
        if (box.empty()) {
          ++clean;
        } else {
          fb.clearRectStreaming(box.x0, box.y0, box.x1, box.y1, {background, depth});
        }
      }
      tilesClean += clean;
    });
    stats_.tilesClean += tilesClean.load();
  } else {
    arena_.parallelFor(std::size_t(fb.height()), 16, [&](std::size_t begin, std::size_t end) {
      fb.clearRows(int(begin), int(end), background, depth);
    });
  }
  std::fill(dirty.begin(), dirty.end(), kEmptyBox);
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
