// framebuffer.h — the render target: linear float RGBA (or, for a frame
// that is written as an 8-bit file, RGBA8 quantized as the file would be), a
// 32-bit float depth buffer with window depth in [0, 1], and the
// primitive-ID buffer.
// Row 0 is the top row of the image (y-down window coordinates), so rows are
// stored in the order image files store them.
// Does not: encode or write files (scenes/image_io does that).
#pragma once

#include <cstdint>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

#include <glm/vec4.hpp>

#include "raster/pixel_box.h"

namespace tessera::raster {

// Largest accepted width or height. Together with the guard band this bounds
// every fixed-point coordinate the setup stage can see (see setup.h).
inline constexpr int kMaxFramebufferDimension = 16384;

// Primitive-ID value of a pixel no triangle covered.
inline constexpr std::uint32_t kNoPrimitive = 0xFFFFFFFFu;

// Which planes a framebuffer holds beyond colour and depth.
enum class PrimitiveIdPlane { Yes, No };

// How the colour plane stores a pixel. Float: linear RGBA, 16 bytes.
// Unorm8: RGBA8, 4 bytes (byte 0 red ... byte 3 alpha), each channel
// quantizeUnorm8 of the float the fragment shader produced, so the plane
// holds exactly the bytes a linear 8-bit PNG of the Float plane would; a
// frame written as such a file is stored in a quarter of the memory traffic
// and needs no conversion pass at output.
enum class ColorPlane { Float, Unorm8 };

// Clamp to [0, 1] for the framebuffer write and the 8-bit encoders; NaN maps
// to 0 (both comparisons are false), so nothing in the framebuffer is ever
// NaN and no input gives an out-of-range byte. (The SIMD lanes' version is
// in interpolation.h.)
inline float clampUnit(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }
inline double clampUnit(double v) { return v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0; }


// round(clamp(c, 0, 1) * 255), halves up; NaN gives 0. Exactly
// floor(255 c + 1/2): a float c in [0, 1] is m 2^-k with m < 2^24, so
// x = 255 c has at most 32 significant bits and is exact in double; x + 0.5
// spans at most 40 - e bits for x in [2^e, 2^(e+1)), exact for e >= -13,
// and below that (x < 2^-12) it truncates to 0 however it rounds. The same
// expression runs in every lane of the kernels' store (fragment_store.h) and in
// the PNG writer's linear quantization (image/image_io.cpp).
inline std::uint8_t quantizeUnorm8(float c) {
  return std::uint8_t(int(double(clampUnit(c)) * 255.0 + 0.5));
}
// The four channels packed as ColorPlane::Unorm8 stores them.
inline std::uint32_t packUnorm8(const glm::vec4& c) {
  return std::uint32_t(quantizeUnorm8(c.r)) | std::uint32_t(quantizeUnorm8(c.g)) << 8 |
         std::uint32_t(quantizeUnorm8(c.b)) << 16 | std::uint32_t(quantizeUnorm8(c.a)) << 24;
}

// What a clear writes: colour, depth, and kNoPrimitive as primitive ID.
struct ClearValues {
  glm::vec4 color;
  float depth = 1.0f;
};

class Renderer;

// The tile depth bound (Framebuffer::tileDepthBounds) of a tile whose stored
// depths all equal `depth`: NaN depths are left out of a bound.
inline float depthBoundOfUniform(float depth) {
  return depth == depth ? depth : -std::numeric_limits<float>::infinity();
}

// Whether two clears write the same bits (a NaN depth equals itself, -0 differs from +0).
bool sameBits(const ClearValues& a, const ClearValues& b);

struct Framebuffer {
  // Throws std::invalid_argument unless 1 <= width, height <= kMaxFramebufferDimension.
  // Without the primitive-ID plane, draws skip the ID write entirely (a frame
  // that does not need IDs does not pay for them) and primitiveIds() is empty.
  // With ColorPlane::Unorm8, colors() is empty and the colour is in
  // rgba8Pixels() (color(x, y) must not be called).
  Framebuffer(int width, int height, PrimitiveIdPlane ids = PrimitiveIdPlane::Yes,
              ColorPlane colorPlane = ColorPlane::Float);

  int width() const { return width_; }
  int height() const { return height_; }
  bool hasPrimitiveIds() const { return !primitiveId_.empty(); }
  ColorPlane colorPlane() const { return colorPlane_; }

  // Colour to `background`, depth to `depth`, primitive IDs to kNoPrimitive.
  void clear(const glm::vec4& background, float depth = 1.0f);

  // A deferred clear (Renderer::clearAtNextDraw): recorded here, applied by
  // the next draw into this framebuffer tile by tile, each tile just before
  // it is rasterized, so the tile is written once while it is in cache
  // instead of streamed out by a clear pass and read back by the draw.
  // While one is pending the planes hold stale values: the bulk readers
  // below throw std::logic_error then (the per-pixel accessors, which the
  // draw's kernels use, do not check).
  void setPendingClear(const ClearValues& values) { pendingClear_ = values; }
  const std::optional<ClearValues>& pendingClear() const { return pendingClear_; }
  void dropPendingClear() { pendingClear_.reset(); }

  // A pixel written through these non-const accessors (or by clear) marks
  // what the renderer tracks unknown: the tile depth bounds (a depth write),
  // so that it never rejects a tile on a stale one, and the tiles' dirty
  // boxes (any write), so that its next clear writes every pixel.
  glm::vec4& color(int x, int y) {
    dirtyBoxesTileSize_ = 0;
    return color_[index(x, y)];
  }
  const glm::vec4& color(int x, int y) const { return color_[index(x, y)]; }
  std::uint32_t& rgba8(int x, int y) {
    dirtyBoxesTileSize_ = 0;
    return rgba8_[index(x, y)];
  }
  std::uint32_t rgba8(int x, int y) const { return rgba8_[index(x, y)]; }
  float& depth(int x, int y) {
    tileDepthBoundsTileSize_ = 0;
    dirtyBoxesTileSize_ = 0;
    return depth_[index(x, y)];
  }
  float depth(int x, int y) const { return depth_[index(x, y)]; }
  std::uint32_t& primitiveId(int x, int y) {
    dirtyBoxesTileSize_ = 0;
    return primitiveId_[index(x, y)];
  }
  std::uint32_t primitiveId(int x, int y) const { return primitiveId_[index(x, y)]; }
  // Pixel (x, y) of each plane for the renderer's kernels (the back end, tile_job.h): the
  // pipeline keeps the tile depth bounds and dirty boxes true for what they
  // write. Anything else writes through the accessors above.
  float* depthRow(int x, int y) { return &depth_[index(x, y)]; }
  glm::vec4* colorRow(int x, int y) { return &color_[index(x, y)]; }
  std::uint32_t* rgba8Row(int x, int y) { return &rgba8_[index(x, y)]; }
  std::uint32_t* primitiveIdRow(int x, int y) { return &primitiveId_[index(x, y)]; }

  const std::vector<glm::vec4>& colors() const { return checkedRead(color_); }
  const std::vector<std::uint32_t>& rgba8Pixels() const { return checkedRead(rgba8_); }
  const std::vector<float>& depths() const { return checkedRead(depth_); }
  const std::vector<std::uint32_t>& primitiveIds() const { return checkedRead(primitiveId_); }

 private:
  // The renderer's clears: they leave the tile depth bounds to it.
  friend class Renderer;

  // clear()'s planes for rows [y0, y1) only (Renderer::clear runs it in parallel).
  void clearRows(int y0, int y1, const glm::vec4& background, float depth = 1.0f);
  // The same for the rectangle [x0, x1) x [y0, y1) only (a deferred clear's tile).
  void clearRect(int x0, int y0, int x1, int y1, const ClearValues& values);
  // clearRect with non-temporal stores, for a rectangle nothing will draw
  // into soon: no read for ownership, and the lines are not kept in cache.
  void clearRectStreaming(int x0, int y0, int x1, int y1, const ClearValues& values);

  // Per-tile upper bounds on the stored depth (Renderer::rasterizeChunks
  // rejects a draw's tile whose triangles all lie behind its bound): for the
  // grid of `tileSize` tiles (TileGrid's order), bound[t] is at least every
  // non-NaN depth stored in tile t (-infinity where all are NaN), or NaN
  // where unknown. Returned all unknown when the tile size differs from the
  // last call's or a write outside the renderer (depth(x, y), clear)
  // happened since.
  std::span<float> tileDepthBounds(int tileSize, std::size_t tileCount) {
    if (tileDepthBoundsTileSize_ != tileSize || tileDepthBounds_.size() != tileCount) {
      tileDepthBounds_.assign(tileCount, std::numeric_limits<float>::quiet_NaN());
      tileDepthBoundsTileSize_ = tileSize;
    }
    return tileDepthBounds_;
  }

  // Per tile of the renderer's grid, a box holding every pixel that may
  // differ from the values of the last clear the renderer applied (what a
  // GPU's fast-clear metadata records, one box per tile): a clear with the
  // same values need rewrite only the boxes, so the background tiles of a
  // frame that the frame before left clear are not written again.
  // dirtyBoxesForClear: the boxes for a clear with `values` on the grid of
  // `tileSize` tiles; when they are unknown for that grid and values (the
  // first clear, another grid's or other values' clear, a write outside the
  // renderer since), every box is kEverywhereBox, and from now on they are
  // kept for this grid and values. The caller clears the boxes and empties them.
  std::span<PixelBox> dirtyBoxesForClear(int tileSize, std::size_t tileCount, const ClearValues& values);
  // Whether dirtyBoxesForClear would return the boxes as they are (known for this grid and values).
  bool dirtyBoxesKnown(int tileSize, std::size_t tileCount, const ClearValues& values) const {
    return dirtyBoxesTileSize_ == tileSize && dirtyBoxes_.size() == tileCount && sameBits(dirtyBoxesClear_, values);
  }
  // dirtyBoxesForDraw: the same boxes for a draw, which widens them by what
  // it may write; empty when unknown for this grid (writes are then not
  // tracked, and the next clear writes everything).
  std::span<PixelBox> dirtyBoxesForDraw(int tileSize, std::size_t tileCount);
  // The boxes unknown: the next clear writes every pixel.
  void forgetDirtyBoxes() { dirtyBoxesTileSize_ = 0; }

  std::size_t index(int x, int y) const { return std::size_t(y) * std::size_t(width_) + std::size_t(x); }
  template <class Plane>
  const Plane& checkedRead(const Plane& plane) const {
    if (pendingClear_) {
      throw std::logic_error("framebuffer read while a deferred clear is pending (draw into it, or call "
                             "Renderer::applyPendingClear first)");
    }
    return plane;
  }

  int width_, height_;
  ColorPlane colorPlane_;
  std::vector<glm::vec4> color_;    // ColorPlane::Float
  std::vector<std::uint32_t> rgba8_;  // ColorPlane::Unorm8
  std::vector<float> depth_;
  std::vector<std::uint32_t> primitiveId_;
  std::optional<ClearValues> pendingClear_;
  std::vector<float> tileDepthBounds_;
  int tileDepthBoundsTileSize_ = 0;  // 0: every bound unknown
  std::vector<PixelBox> dirtyBoxes_;
  ClearValues dirtyBoxesClear_{};    // the clear the boxes are relative to
  int dirtyBoxesTileSize_ = 0;       // 0: unknown
};

}  // namespace tessera::raster
