// render_fixture.h — shared set-up of the shading render tests: a quad
// facing the camera, orthographic and perspective cameras, one call that
// renders through raster::Renderer + drawLitMesh, and the analytic surface
// point of a pixel centre (the inverse of the camera for a known plane).
// Does not: compute expected colours (lighting_reference.h does).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "raster/framebuffer.h"
#include "raster/draw.h"
#include "shading/lit_draw.h"

namespace tessera::testing {

inline constexpr int kWidth = 64;
inline constexpr int kHeight = 48;
// Orthographic view volume: 8 px per unit, so quad corners at integer units
// land exactly on pixel corners and the fixed-point snap moves nothing.
inline constexpr float kLeft = -4.0f, kRight = 4.0f, kBottom = -3.0f, kTop = 3.0f;

inline shading::Camera orthoCamera() {
  shading::Camera camera;
  camera.clipFromEye = glm::ortho(kLeft, kRight, kBottom, kTop, 0.5f, 50.0f);
  return camera;
}

inline shading::Camera perspectiveCamera(const glm::vec3& eye, const glm::vec3& target) {
  shading::Camera camera;
  camera.eyeFromWorld = glm::lookAt(eye, target, glm::vec3(0.0f, 1.0f, 0.0f));
  camera.clipFromEye = glm::perspective(glm::radians(50.0f), float(kWidth) / float(kHeight), 0.5f, 50.0f);
  return camera;
}

// The square |x|, |y| <= half in the plane z = z, counter-clockwise seen
// from +z (front facing an eye on the +z side) unless `reversed`, with the
// matching analytic normal when `withNormals`.
inline shading::Mesh quadMesh(float z, float half = 6.0f, bool reversed = false, bool withNormals = true) {
  shading::Mesh mesh;
  mesh.positions = {{-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z}};
  mesh.indices = reversed ? std::vector<std::uint32_t>{0, 2, 1, 0, 3, 2} : std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3};
  if (withNormals) mesh.normals.assign(4, glm::vec3(0.0f, 0.0f, reversed ? -1.0f : 1.0f));
  return mesh;
}

// A planar n x n grid over [-1, 1]^2 in z = 0, facing +z, no normals.
inline shading::Mesh gridMesh(int n) {
  shading::Mesh mesh;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) mesh.positions.push_back({-1.0f + 2.0f * i / n, -1.0f + 2.0f * j / n, 0.0f});
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = a + std::uint32_t(n) + 2, d = a + std::uint32_t(n) + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
    }
  }
  return mesh;
}

inline raster::Framebuffer renderLit(const shading::Mesh& mesh, const shading::LightingEnvironment& lighting,
                                     const shading::Surface& surface, const shading::Camera& camera,
                                     raster::CullMode cull = raster::CullMode::Back,
                                     const glm::mat4& worldFromModel = glm::mat4(1.0f)) {
  raster::Renderer renderer(raster::RenderOptions{2, 16});
  raster::Framebuffer fb(kWidth, kHeight);
  fb.clear(glm::vec4(0.0f));
  raster::RasterState state;
  state.cull = cull;
  shading::drawLitMesh(renderer, fb, state, mesh, worldFromModel, camera, lighting, surface, 0);
  return fb;
}

// Normalized device coordinates of pixel (x, y)'s centre; rows count down.
inline glm::dvec2 pixelNdc(int x, int y) {
  return {(x + 0.5) / kWidth * 2.0 - 1.0, 1.0 - (y + 0.5) / kHeight * 2.0};
}

// Eye-space point of the orthographic camera's pixel centre on the plane z = z.
inline glm::dvec3 orthoSurfacePoint(int x, int y, double z) {
  const glm::dvec2 ndc = pixelNdc(x, y);
  return {kLeft + (ndc.x + 1.0) / 2.0 * (kRight - kLeft), kBottom + (ndc.y + 1.0) / 2.0 * (kTop - kBottom), z};
}

// Eye-space point where the perspective camera's ray through pixel (x, y)'s
// centre meets the plane through eye-space point `onPlane` with normal `n`.
inline glm::dvec3 perspectiveSurfacePoint(const shading::Camera& camera, int x, int y, const glm::dvec3& onPlane,
                                          const glm::dvec3& n) {
  const glm::dvec2 ndc = pixelNdc(x, y);
  // glm::perspective: x_clip = P00 x, y_clip = P11 y, w_clip = -z.
  const glm::dvec3 ray(ndc.x / double(camera.clipFromEye[0][0]), ndc.y / double(camera.clipFromEye[1][1]), -1.0);
  return ray * (glm::dot(onPlane, n) / glm::dot(ray, n));
}

inline bool covered(const raster::Framebuffer& fb, int x, int y) { return fb.primitiveId(x, y) != raster::kNoPrimitive; }

}  // namespace tessera::testing
