#include "raster/framebuffer.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <stdexcept>
#include <string>

namespace tessera::raster {

Framebuffer::Framebuffer(int width, int height, PrimitiveIdPlane ids, ColorPlane colorPlane)
    : width_(width), height_(height), colorPlane_(colorPlane) {
  if (width < 1 || height < 1 || width > kMaxFramebufferDimension || height > kMaxFramebufferDimension) {
    throw std::invalid_argument("framebuffer size " + std::to_string(width) + "x" + std::to_string(height) +
                                " outside 1.." + std::to_string(kMaxFramebufferDimension));
  }
  const std::size_t n = std::size_t(width) * std::size_t(height);
  if (colorPlane == ColorPlane::Float) {
    color_.resize(n);
  } else {
    rgba8_.resize(n);
  }
  depth_.resize(n);
  if (ids == PrimitiveIdPlane::Yes) primitiveId_.resize(n);
  clear(glm::vec4(0.0f));
}

bool sameBits(const ClearValues& a, const ClearValues& b) {
  const float fa[5] = {a.color.r, a.color.g, a.color.b, a.color.a, a.depth};
  const float fb[5] = {b.color.r, b.color.g, b.color.b, b.color.a, b.depth};
  return std::memcmp(fa, fb, sizeof fa) == 0;
}

void Framebuffer::clear(const glm::vec4& background, float depth) {
  pendingClear_.reset();
  tileDepthBoundsTileSize_ = 0;
  dirtyBoxesTileSize_ = 0;
  clearRows(0, height_, background, depth);
}

std::span<PixelBox> Framebuffer::dirtyBoxesForClear(int tileSize, std::size_t tileCount, const ClearValues& values) {
  if (!dirtyBoxesKnown(tileSize, tileCount, values)) {
    dirtyBoxes_.assign(tileCount, kEverywhereBox);
    dirtyBoxesTileSize_ = tileSize;
    dirtyBoxesClear_ = values;
  }
  return dirtyBoxes_;
}

std::span<PixelBox> Framebuffer::dirtyBoxesForDraw(int tileSize, std::size_t tileCount) {
  if (dirtyBoxesTileSize_ != tileSize || dirtyBoxes_.size() != tileCount) {
    dirtyBoxesTileSize_ = 0;
    return {};
  }
  return dirtyBoxes_;
}

void Framebuffer::clearRows(int y0, int y1, const glm::vec4& background, float depth) {
  const std::size_t begin = index(0, y0), end = index(0, y1);
  if (colorPlane_ == ColorPlane::Float) {
    std::fill(color_.begin() + std::ptrdiff_t(begin), color_.begin() + std::ptrdiff_t(end), background);
  } else {
    std::fill(rgba8_.begin() + std::ptrdiff_t(begin), rgba8_.begin() + std::ptrdiff_t(end), packUnorm8(background));
  }
  std::fill(depth_.begin() + std::ptrdiff_t(begin), depth_.begin() + std::ptrdiff_t(end), depth);
  if (!primitiveId_.empty()) {
    std::fill(primitiveId_.begin() + std::ptrdiff_t(begin), primitiveId_.begin() + std::ptrdiff_t(end), kNoPrimitive);
  }
}

void Framebuffer::clearRect(int x0, int y0, int x1, int y1, const ClearValues& values) {
  const std::ptrdiff_t n = x1 - x0;
  const std::uint32_t packed = packUnorm8(values.color);
  for (int y = y0; y < y1; ++y) {
    const std::ptrdiff_t row = std::ptrdiff_t(index(x0, y));
    if (colorPlane_ == ColorPlane::Float) {
      std::fill_n(color_.begin() + row, n, values.color);
    } else {
      std::fill_n(rgba8_.begin() + row, n, packed);
    }
    std::fill_n(depth_.begin() + row, n, values.depth);
    if (!primitiveId_.empty()) std::fill_n(primitiveId_.begin() + row, n, kNoPrimitive);
  }
}

void Framebuffer::clearRectStreaming(int x0, int y0, int x1, int y1, const ClearValues& values) {
#if defined(__SSE2__)
  // glm::vec4 is 16 bytes and std::vector's storage comes from operator new
  // (16-byte aligned on x86-64), so every colour pixel is one aligned 16-byte
  // streaming store; the alignment is checked anyway (glm::vec4 itself only
  // asks for 4), and a misaligned plane takes plain stores. Depth and IDs go
  // 4 at a time from the first 16-byte boundary, the ends scalar.
  if (colorPlane_ == ColorPlane::Float && (reinterpret_cast<std::uintptr_t>(color_.data()) & 15u) != 0) {
    clearRect(x0, y0, x1, y1, values);
    return;
  }
  const __m128 color = _mm_loadu_ps(&values.color.x);
  const __m128 depth = _mm_set1_ps(values.depth);
  const __m128i id = _mm_set1_epi32(int(kNoPrimitive));
  auto fill4 = [&](auto* row, int n, auto value, auto scalar, auto store) {
    int i = 0;
    for (; i < n && (reinterpret_cast<std::uintptr_t>(row + i) & 15u) != 0; ++i) row[i] = scalar;
    for (; i + 4 <= n; i += 4) store(row + i, value);
    for (; i < n; ++i) row[i] = scalar;
  };
  const std::uint32_t packedScalar = packUnorm8(values.color);
  const __m128i packed = _mm_set1_epi32(int(packedScalar));
  auto streamInts = [](std::uint32_t* p, __m128i v) { _mm_stream_si128(reinterpret_cast<__m128i*>(p), v); };
  for (int y = y0; y < y1; ++y) {
    if (colorPlane_ == ColorPlane::Float) {
      glm::vec4* c = &color_[index(x0, y)];
      for (int x = 0; x < x1 - x0; ++x) _mm_stream_ps(&c[x].x, color);
    } else {
      fill4(&rgba8_[index(x0, y)], x1 - x0, packed, packedScalar, streamInts);
    }
    fill4(&depth_[index(x0, y)], x1 - x0, depth, values.depth, [](float* p, __m128 v) { _mm_stream_ps(p, v); });
    if (!primitiveId_.empty()) {
      fill4(&primitiveId_[index(x0, y)], x1 - x0, id, kNoPrimitive, streamInts);
    }
  }
  _mm_sfence();  // streaming stores are weakly ordered: complete them before the task ends
#else
  clearRect(x0, y0, x1, y1, values);
#endif
}

}  // namespace tessera::raster
