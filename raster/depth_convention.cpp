#include "raster/depth_convention.h"

#include <glm/ext/matrix_clip_space.hpp>

namespace tessera::raster {

namespace {

bool zeroToOne(const DepthConvention& c) { return c.range == ClipDepthRange::ZeroToOne; }

// The depth row z_clip = a z_eye + b w_eye (column-major: m[2][2] = a,
// m[3][2] = b) that maps the near plane to zNearNdc and the far plane to
// zFarNdc. Perspective (w_clip = -z_eye = d): z_ndc = -a + b / d, so
//   -a + b / n = zNearNdc, -a + b / f = zFarNdc
//   => b = (zNearNdc - zFarNdc) n f / (f - n), a = b / f - zFarNdc.
// Orthographic (w_clip = 1): z_ndc = -a d + b, so
//   a = -(zFarNdc - zNearNdc) / (f - n), b = zNearNdc - (zFarNdc - zNearNdc) n / (f - n).
// (zNearNdc, zFarNdc) = (-1, 1) gives glm's -(f + n) / (f - n), -2 f n / (f - n)
// and -2 / (f - n), -(f + n) / (f - n). Both in double from the float inputs,
// rounded once.
void setPerspectiveDepthRow(glm::mat4& m, double n, double f, double zNearNdc, double zFarNdc) {
  const double b = (zNearNdc - zFarNdc) * n * f / (f - n);
  const double a = b / f - zFarNdc;
  m[2][2] = float(a);
  m[3][2] = float(b);
}

void setOrthographicDepthRow(glm::mat4& m, double n, double f, double zNearNdc, double zFarNdc) {
  const double a = -(zFarNdc - zNearNdc) / (f - n);
  const double b = zNearNdc - (zFarNdc - zNearNdc) * n / (f - n);
  m[2][2] = float(a);
  m[3][2] = float(b);
}

}  // namespace

float clearDepth(const DepthConvention& c) { return c.reversed ? 0.0f : 1.0f; }

DepthFunc nearerPasses(const DepthConvention& c) { return c.reversed ? DepthFunc::Greater : DepthFunc::Less; }

double nearNdcZ(const DepthConvention& c) {
  if (c.reversed) return 1.0;
  return zeroToOne(c) ? 0.0 : -1.0;
}

double farNdcZ(const DepthConvention& c) {
  if (!c.reversed) return 1.0;
  return zeroToOne(c) ? 0.0 : -1.0;
}

glm::mat4 perspectiveProjection(float fovyRadians, float aspect, float zNear, float zFar, const DepthConvention& c) {
  glm::mat4 m = glm::perspectiveRH_NO(fovyRadians, aspect, zNear, zFar);
  if (zeroToOne(c) || c.reversed) setPerspectiveDepthRow(m, zNear, zFar, nearNdcZ(c), farNdcZ(c));
  return m;
}

glm::mat4 orthographicProjection(float left, float right, float bottom, float top, float zNear, float zFar,
                                 const DepthConvention& c) {
  glm::mat4 m = glm::orthoRH_NO(left, right, bottom, top, zNear, zFar);
  if (zeroToOne(c) || c.reversed) setOrthographicDepthRow(m, zNear, zFar, nearNdcZ(c), farNdcZ(c));
  return m;
}

}  // namespace tessera::raster
