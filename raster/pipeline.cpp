#include "raster/pipeline.h"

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
  // 16 rows per range: large enough to stream, small enough to balance.
  arena_.parallelFor(std::size_t(fb.height()), 16, [&](std::size_t begin, std::size_t end) {
    fb.clearRows(int(begin), int(end), background, depth);
  });
  fb.dropPendingClear();
  const TileGrid grid(fb.width(), fb.height(), tileSize_);
  std::span<float> bounds = fb.tileDepthBounds(tileSize_, grid.tileCount());
  std::fill(bounds.begin(), bounds.end(), depthBoundOfUniform(depth));
  // Every pixel now holds the clear values: every dirty box empty.
  if (clearOnlyDirtyBoxes_) {
    std::span<PixelBox> dirty = fb.dirtyBoxesForClear(tileSize_, grid.tileCount(), {background, depth});
    std::fill(dirty.begin(), dirty.end(), kEmptyBox);
  } else {
    fb.forgetDirtyBoxes();
  }
  stats_.msClear += timer.lapMs();
}

void Renderer::clearAtNextDraw(Framebuffer& fb, const glm::vec4& background, float depth) {
  fb.setPendingClear({background, depth});
}

void Renderer::applyPendingClear(Framebuffer& fb) {
  if (const std::optional<ClearValues> pending = fb.pendingClear()) clear(fb, pending->color, pending->depth);
}

}  // namespace tessera::raster
