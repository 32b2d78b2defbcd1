#include "raster/framebuffer.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tessera::raster {

Framebuffer::Framebuffer(int width, int height, PrimitiveIdPlane ids) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > kMaxFramebufferDimension || height > kMaxFramebufferDimension) {
    throw std::invalid_argument("framebuffer size " + std::to_string(width) + "x" + std::to_string(height) +
                                " outside 1.." + std::to_string(kMaxFramebufferDimension));
  }
  const std::size_t n = std::size_t(width) * std::size_t(height);
  color_.resize(n);
  depth_.resize(n);
  if (ids == PrimitiveIdPlane::Yes) primitiveId_.resize(n);
  clear(glm::vec4(0.0f));
}

void Framebuffer::clear(const glm::vec4& background, float depth) { clearRows(0, height_, background, depth); }

void Framebuffer::clearRows(int y0, int y1, const glm::vec4& background, float depth) {
  const std::size_t begin = index(0, y0), end = index(0, y1);
  std::fill(color_.begin() + std::ptrdiff_t(begin), color_.begin() + std::ptrdiff_t(end), background);
  std::fill(depth_.begin() + std::ptrdiff_t(begin), depth_.begin() + std::ptrdiff_t(end), depth);
  if (!primitiveId_.empty()) {
    std::fill(primitiveId_.begin() + std::ptrdiff_t(begin), primitiveId_.begin() + std::ptrdiff_t(end), kNoPrimitive);
  }
}

}  // namespace tessera::raster
