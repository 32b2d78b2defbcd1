// vertex_stage.h — the vertex stage of a draw (Renderer::shadeVertexRangeAt):
// the vertex shader over a range of vertices into packed clip positions and
// varyings, and each vertex inside the guard band snapped once for setup.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "raster/clip.h"
#include "raster/renderer.h"
#include "raster/setup.h"
#include "raster/shader_api.h"

namespace tessera::raster {

template <VertexShader VS>
void Renderer::shadeVertexRangeAt(std::span<const typename VS::Vertex> vertices, std::size_t first,
                                  std::size_t last, const VS& vs, const Viewport& viewport, float* outputs,
                                  SnappedVertex* snapped, std::uint8_t* inside) {
  using Varyings = typename VS::template Varyings<float>;
  constexpr int kVertexVaryings = kVaryingFloats<Varyings>;
  constexpr std::size_t kStride = 4 + std::size_t(kVertexVaryings);
  // Into packed floats [x, y, z, w, varyings...] per vertex; then each vertex
  // inside the guard band (TrivialAccept) is snapped once (snapVertex depends
  // on the vertex alone, so this equals snapping it in every triangle that
  // uses it).
  const std::size_t count = last - first;
  if constexpr (BatchVertexShader<VS>) {
    vs.shadeVertices(vertices.subspan(first, count), outputs);
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      const ShadedVertex<Varyings> v = vs.shadeVertex(vertices[first + i]);
      float* out = outputs + i * kStride;
      out[0] = v.posClip.x;
      out[1] = v.posClip.y;
      out[2] = v.posClip.z;
      out[3] = v.posClip.w;
      if constexpr (kVertexVaryings > 0) {
        std::memcpy(out + 4, &v.varyings, sizeof(float) * std::size_t(kVertexVaryings));
      }
    }
  }
  const TrivialAccept triviallyInside(viewport);
  for (std::size_t i = 0; i < count; ++i) {
    const float* out = outputs + i * kStride;
    inside[i] = triviallyInside.inside(out);
    if (inside[i]) snapped[i] = snapVertex(out, viewport);
  }
}

}  // namespace tessera::raster
