// test_shaders.h — minimal shader pairs for the raster tests.
//
// Vertex: {posClip, N floats} -> passed through unchanged as N varyings.
// Fragment shader: colour = (primitiveId, frontFacing, attr[0], attr[1]),
// optionally counting every shaded lane per pixel into a caller-owned array;
// in the immediate shading order (every depth-passing fragment shaded) that
// lets a single draw reveal a pixel covered twice.
// Does not: light anything or transform positions (tests supply clip space).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

#include "raster/shader_api.h"

namespace tessera::testing {

// Varyings of N floats. Both stages name the same alias, so ShaderPair holds.
template <int N>
struct AttrVaryingsOf {
  template <class F>
  struct Type {
    F attr[N];
  };
};
template <>
struct AttrVaryingsOf<0> {
  template <class F>
  using Type = raster::NoVaryings<F>;
};

template <int N>
struct AttrVertex {
  glm::vec4 posClip;
  std::array<float, N> attr;
};

template <int N>
struct PassThroughVS {
  using Vertex = AttrVertex<N>;
  template <class F>
  using Varyings = typename AttrVaryingsOf<N>::template Type<F>;

  raster::ShadedVertex<Varyings<float>> shadeVertex(const Vertex& v) const {
    raster::ShadedVertex<Varyings<float>> out{};
    out.posClip = v.posClip;
    if constexpr (N > 0) {
      for (int i = 0; i < N; ++i) out.varyings.attr[i] = v.attr[i];
    }
    return out;
  }
};

// Colour r = primitiveId * 2^-24 (exact, and inside the framebuffer's [0, 1]
// clamp, below 2^24), g = frontFacing,
// b = attr[0], a = attr[1] (0 where not declared). When `counts` is set,
// adds one to counts[y*width + x] for every lane of ctx.mask.
// Scale of the primitive ID in IdColourFS's red channel.
inline constexpr float kIdScale = 1.0f / 16777216.0f;

// kEveryFragment selects the pipeline's immediate order (shader_api.h
// kShadeEveryFragment): every fragment passing the depth test is shaded, in
// submission order. Otherwise the pipeline's default order applies.
template <int N, bool kEveryFragment = false>
struct IdColourFS {
  template <class F>
  using Varyings = typename AttrVaryingsOf<N>::template Type<F>;
  static constexpr bool kShadeEveryFragment = kEveryFragment;

  std::atomic<std::uint32_t>* counts = nullptr;
  std::atomic<std::uint32_t>* outOfBounds = nullptr;  // lanes reported outside the framebuffer
  int width = 0, height = 0;

  raster::LaneVec4<raster::FloatLanes> shadeFragments(const Varyings<raster::FloatLanes>& in,
                                                      const raster::FragmentContext& ctx) const {
    if (counts != nullptr) {
      for (int i = 0; i < raster::kLanes; ++i) {
        if (!(ctx.mask & (1u << i))) continue;
        const int x = ctx.x[i], y = ctx.y[i];
        if (x < 0 || x >= width || y < 0 || y >= height) {
          outOfBounds->fetch_add(1, std::memory_order_relaxed);
          continue;
        }
        counts[std::size_t(y) * std::size_t(width) + std::size_t(x)].fetch_add(1, std::memory_order_relaxed);
      }
    }
    raster::LaneVec4<raster::FloatLanes> out{raster::FloatLanes(float(ctx.primitiveId) * kIdScale),
                                             raster::FloatLanes(ctx.frontFacing ? 1.0f : 0.0f),
                                             raster::FloatLanes(0.0f), raster::FloatLanes(0.0f)};
    if constexpr (N > 0) out.z = in.attr[0];
    if constexpr (N > 1) out.w = in.attr[1];
    return out;
  }
};

// Per-pixel write counter for IdColourFS.
class PixelCounts {
 public:
  PixelCounts(int width, int height)
      : width_(width), height_(height), counts_(std::size_t(width) * std::size_t(height)) {}
  // Counts every depth-passing fragment (immediate order) by default.
  template <int N, bool kEveryFragment = true>
  IdColourFS<N, kEveryFragment> shader() {
    return IdColourFS<N, kEveryFragment>{counts_.data(), &outOfBounds_, width_, height_};
  }
  std::uint32_t outOfBounds() const { return outOfBounds_.load(); }
  std::uint32_t at(int x, int y) const {
    return counts_[std::size_t(y) * std::size_t(width_) + std::size_t(x)].load(std::memory_order_relaxed);
  }

 private:
  int width_, height_;
  std::vector<std::atomic<std::uint32_t>> counts_;
  std::atomic<std::uint32_t> outOfBounds_{0};
};

}  // namespace tessera::testing
