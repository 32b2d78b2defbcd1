// normals.cpp — Tessera's pluggable shaders in one file: a shader pair of our
// own (eye-space normals as colours, 0.5 n + 0.5) drawn through the same
// Renderer::draw as the built-in lighting paths. Usage: tessera-example-normals OUT.png
#include <cstdio>
#include <exception>
#include <span>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "raster/draw.h"    // Renderer, Framebuffer, the shader contract (raster/shader_api.h)
#include "image/image_io.h"    // writeImage
#include "scenes/shapes.h"      // makeSphere

using tessera::raster::FloatLanes;
using tessera::raster::LaneVec3;
using tessera::raster::LaneVec4;

// What the vertex stage hands to the fragment stage. A template over the lane
// type: F = float for one vertex, F = FloatLanes for a packet of 8 fragments.
// The pipeline interpolates exactly these floats, perspective-correctly.
template <class F>
struct NormalVaryings {
  LaneVec3<F> normalEye;
};

struct SphereVertex {
  glm::vec3 position, normal;
};

struct NormalVertexShader {
  using Vertex = SphereVertex;
  template <class F>
  using Varyings = NormalVaryings<F>;

  glm::mat4 clipFromModel;
  glm::mat3 eyeFromModelNormals;  // the inverse transpose of the model-view (here a rotation)

  tessera::raster::ShadedVertex<Varyings<float>> shadeVertex(const Vertex& in) const {
    const glm::vec3 n = eyeFromModelNormals * in.normal;
    return {clipFromModel * glm::vec4(in.position, 1.0f), Varyings<float>{{n.x, n.y, n.z}}};
  }
};

struct NormalFragmentShader {
  template <class F>
  using Varyings = NormalVaryings<F>;

  // Runs on 8 fragments at once; every operation is lane-wise, as in GLSL.
  LaneVec4<FloatLanes> shadeFragments(const Varyings<FloatLanes>& in, const tessera::raster::FragmentContext&) const {
    // Interpolation shortens unit normals; it never makes one zero on a sphere.
    const LaneVec3<FloatLanes> n = tessera::raster::normalize(in.normalEye);
    return {0.5f * n.x + 0.5f, 0.5f * n.y + 0.5f, 0.5f * n.z + 0.5f, 1.0f};
  }
};

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.png\n", argv[0]);
    return 2;
  }
  try {
    // The unit sphere at the origin, seen from (0, 0, 3); row 0 of the image is its top.
    const tessera::shading::Mesh sphere = tessera::scenes::makeSphere({.stacks = 64, .slices = 128, .radius = 1.0f});
    std::vector<SphereVertex> vertices;
    for (std::size_t i = 0; i < sphere.positions.size(); ++i) vertices.push_back({sphere.positions[i], sphere.normals[i]});

    const int width = 160, height = 120;
    const glm::mat4 eyeFromWorld = glm::lookAt(glm::vec3(0, 0, 3), glm::vec3(0, 0, 0), glm::vec3(0, 1, 0));
    const glm::mat4 clipFromEye = glm::perspective(glm::radians(45.0f), float(width) / float(height), 0.1f, 10.0f);
    const NormalVertexShader vs{clipFromEye * eyeFromWorld, glm::mat3(eyeFromWorld)};

    tessera::raster::Renderer renderer;  // all hardware threads; the image is the same for any count
    tessera::raster::Framebuffer fb(width, height);
    renderer.clear(fb, glm::vec4(0, 0, 0, 0));  // transparent black where nothing is drawn
    renderer.draw(fb, tessera::raster::RasterState{}, std::span<const SphereVertex>(vertices),
                  std::span<const std::uint32_t>(sphere.indices), vs, NormalFragmentShader{});
    tessera::image::writeImage(fb, argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera-example-normals: %s\n", e.what());
    return 1;
  }
  return 0;
}
