// shader_api.h — the whole contract between the pipeline and a shader.
//
// A shader pair is two const, stateless-per-call functors:
//   vertex stage:   Vertex -> ShadedVertex{posClip, Varyings<float>}
//   fragment stage: Varyings<FloatLanes> (8 pixels, structure of arrays; 16
//                   for shaders that also take WideFloatLanes, see below)
//                   + FragmentContext -> linear RGBA per lane.
// Varyings are a class template over the lane type, declared by the shader:
//   template <class F> struct PhongVaryings { LaneVec3<F> normalEye, posEye; };
// Varyings<float> must consist of floats only; Varyings<FloatLanes> is then
// exactly its structure-of-arrays packet (float k of every lane together).
// The pipeline interpolates exactly the floats a shader declares, so a shader
// with fewer varyings interpolates fewer. All varyings are interpolated
// perspective-correctly (GLSL `smooth`).
// Does not: let the fragment stage write depth (so depth is always tested
// before shading, "early Z"), discard, blend, or read derivatives.
#pragma once

#include <concepts>
#include <cstdint>
#include <span>
#include <type_traits>

#include <glm/vec4.hpp>

#include "raster/lane_vec.h"
#include "raster/lanes.h"

namespace tessera::raster {

// Output of the vertex stage for one vertex.
template <class VaryingsT>
struct ShadedVertex {
  glm::vec4 posClip;   // clip-space position (OpenGL convention, -w <= z <= w)
  VaryingsT varyings;  // interpolated across the triangle
};

// Per-packet facts the fragment stage may use. All lanes of a packet belong
// to one triangle; they need not be adjacent pixels (see shade_pass.h).
template <int N>
struct BasicFragmentContext {
  std::uint32_t primitiveId;  // input triangle index, counted across the frame's draws
  bool frontFacing;           // counter-clockwise in NDC (the lecture's right-hand rule)
  LaneMask mask;              // lanes that will be written (covered, depth-passed)
  int x[N], y[N];             // window pixel of each lane (y counts rows top-down)
};
using FragmentContext = BasicFragmentContext<kLanes>;

// A fragment shader normally sees only the fragments that end up visible
// (shade_pass.h shades after the tile's depth test is resolved). One that must
// observe every fragment passing the depth test, in submission order, declares
//   static constexpr bool kShadeEveryFragment = true;
// and the pipeline asks with the concept ShadesEveryFragment<FS>.
template <class FS>
concept ShadesEveryFragment = requires { requires FS::kShadeEveryFragment; };

// A fragment shader whose colour for a lane depends only on that lane's
// varyings and pixel and on ctx.frontFacing (not on ctx.primitiveId, and not
// on other lanes) declares
//   static constexpr bool kPacketsMayMixTriangles = true;
// The deferred pass 2 may then shade the pixels of several small triangles of
// one facing in one packet (mixed_packets.h); ctx.primitiveId is
// then that of the packet's first lane. The pipeline asks with the concept
// PacketsMayMixTriangles<FS>.
template <class FS>
concept PacketsMayMixTriangles = requires { requires FS::kPacketsMayMixTriangles; };

// An empty set of varyings (a shader that needs none).
template <class F>
struct alignas(float) NoVaryings {};

// Number of floats in one vertex's varyings.
template <class V>
inline constexpr int kVaryingFloats = std::is_empty_v<V> ? 0 : int(sizeof(V) / sizeof(float));

template <template <class> class Varyings>
concept VaryingsFamily =
    std::is_trivially_copyable_v<Varyings<float>> && std::is_standard_layout_v<Varyings<float>> &&
    alignof(Varyings<float>) == alignof(float) &&
    (std::is_empty_v<Varyings<float>> || sizeof(Varyings<float>) % sizeof(float) == 0) &&
    (std::is_empty_v<Varyings<float>> ||
     sizeof(Varyings<FloatLanes>) == sizeof(Varyings<float>) * kLanes);

template <class VS>
concept VertexShader =
    VaryingsFamily<VS::template Varyings> &&
    requires(const VS& vs, const typename VS::Vertex& in) {
      { vs.shadeVertex(in) } -> std::same_as<ShadedVertex<typename VS::template Varyings<float>>>;
    };

template <class FS>
concept FragmentShader =
    VaryingsFamily<FS::template Varyings> &&
    requires(const FS& fs, const typename FS::template Varyings<FloatLanes>& in,
             const FragmentContext& ctx) {
      { fs.shadeFragments(in, ctx) } -> std::same_as<LaneVec4<FloatLanes>>;
    };

// A fragment shader may also shade packets of kWideLanes pixels (the
// deferred pass 2 uses them where the instruction set has 16-lane registers,
// raster/lanes.h): it then declares shadeFragments as a template on the
// width, e.g.
//   template <int N>
//   LaneVec4<BasicFloatLanes<N>> shadeFragments(const Varyings<BasicFloatLanes<N>>&,
//                                               const BasicFragmentContext<N>&) const;
// computing every lane exactly as the 8-lane packet does.
template <class FS>
concept WideFragmentShader =
    FragmentShader<FS> &&
    (std::is_empty_v<typename FS::template Varyings<float>> ||
     sizeof(typename FS::template Varyings<WideFloatLanes>) == sizeof(typename FS::template Varyings<float>) * kWideLanes) &&
    requires(const FS& fs, const typename FS::template Varyings<WideFloatLanes>& in,
             const BasicFragmentContext<kWideLanes>& ctx) {
      { fs.shadeFragments(in, ctx) } -> std::same_as<LaneVec4<WideFloatLanes>>;
    };

// A vertex shader may also shade a range of vertices at once (to run its
// work in packets, for example per-vertex lighting on the target's lane
// width): it then declares
//   void shadeVertices(std::span<const Vertex> in, float* out) const;
// writing vertex i's [posClip.x, y, z, w, varyings...] at out + i * (4 +
// kVaryingFloats), with exactly the bits shadeVertex gives. The pipeline
// then calls it on disjoint ranges, in parallel.
template <class VS>
concept BatchVertexShader = VertexShader<VS> && requires(const VS& vs, std::span<const typename VS::Vertex> in,
                                                          float* out) {
  { vs.shadeVertices(in, out) } -> std::same_as<void>;
};

// The two stages agree on what travels between them.
template <class VS, class FS>
concept ShaderPair = VertexShader<VS> && FragmentShader<FS> &&
                     std::same_as<typename VS::template Varyings<float>,
                                  typename FS::template Varyings<float>>;

}  // namespace tessera::raster
