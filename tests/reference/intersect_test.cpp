// Pins reference/intersect.cpp: hits at hand-computed parameters, and for the
// torus, residuals of random rays against the implicit equation.
#include "reference/intersect.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace tessera::reference {
namespace {

void expectVecNear(const glm::dvec3& a, const glm::dvec3& b, double tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

TEST(PolynomialRoots, FindsEveryRootOfAQuarticInOrder) {
  // (s - 1)(s - 2)(s - 3)(s - 4) = s^4 - 10 s^3 + 35 s^2 - 50 s + 24
  const double c[5] = {24, -50, 35, -10, 1};
  double roots[4];
  ASSERT_EQ(polynomialRoots(c, 4, 0.0, 10.0, roots), 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(roots[i], i + 1, 1e-14);
  EXPECT_EQ(polynomialRoots(c, 4, 1.5, 3.5, roots), 2);  // only those in range
  EXPECT_NEAR(roots[0], 2.0, 1e-14);
  EXPECT_NEAR(roots[1], 3.0, 1e-14);
}

TEST(PolynomialRoots, SeparatesCloseRoots) {
  // (s + 1)(s - 0.5)(s - 1 - e)(s - 1 + e): a pair 2e-6 apart (a near-tangent
  // ray's two crossings). Near the pair |p| ~ e^2 = 1e-12, far above the
  // ~1e-15 rounding of evaluating p, so the pair is resolvable in double.
  const double e = 1e-6;
  double c[5] = {1, 0, 0, 0, 0};  // the product, built factor by factor
  for (const double root : {-1.0, 0.5, 1.0 - e, 1.0 + e}) {
    for (int i = 4; i >= 0; --i) c[i] = (i > 0 ? c[i - 1] : 0.0) - root * c[i];
  }
  double roots[4];
  ASSERT_EQ(polynomialRoots(c, 4, -2.0, 2.0, roots), 4);
  EXPECT_NEAR(roots[0], -1.0, 1e-14);
  EXPECT_NEAR(roots[1], 0.5, 1e-14);
  EXPECT_NEAR(roots[2], 1.0 - e, 1e-9);
  EXPECT_NEAR(roots[3], 1.0 + e, 1e-9);
}

TEST(IntersectSphere, BothCrossingsWithOutwardNormals) {
  const Ray ray{{0.5, 0.0, 5.0}, {0.0, 0.0, -2.0}};  // t counts half units
  const ShapeHits hits = intersectSphere({.radius = 1.0f}, ray, 0.0, 100.0);
  ASSERT_EQ(hits.count, 2);
  const double z = std::sqrt(0.75);
  EXPECT_NEAR(hits.hits[0].t, (5.0 - z) / 2.0, 1e-15);
  EXPECT_NEAR(hits.hits[1].t, (5.0 + z) / 2.0, 1e-15);
  expectVecNear(hits.hits[0].normalModel, {0.5, 0.0, z}, 1e-15);
  expectVecNear(hits.hits[1].normalModel, {0.5, 0.0, -z}, 1e-15);
  // The range clips: only the far crossing lies beyond t = 2.5.
  EXPECT_EQ(intersectSphere({.radius = 1.0f}, ray, 2.5, 100.0).count, 1);
  // A miss by 1e-9 of the radius.
  EXPECT_EQ(intersectSphere({.radius = 1.0f}, Ray{{1.0 + 1e-9, 0.0, 5.0}, {0.0, 0.0, -1.0}}, 0.0, 100.0).count, 0);
  EXPECT_EQ(intersectSphere({.radius = 1.0f}, Ray{{1.0 - 1e-9, 0.0, 5.0}, {0.0, 0.0, -1.0}}, 0.0, 100.0).count, 2);
}

TEST(IntersectCube, EntersAndLeavesThroughTheRightFaces) {
  const Ray ray{{0.1, 0.2, 3.0}, {0.0, 0.0, -1.0}};
  const ShapeHits hits = intersectCube({.size = 2.0f}, ray, 0.0, 100.0);
  ASSERT_EQ(hits.count, 2);
  EXPECT_DOUBLE_EQ(hits.hits[0].t, 2.0);
  EXPECT_DOUBLE_EQ(hits.hits[1].t, 4.0);
  expectVecNear(hits.hits[0].normalModel, {0, 0, 1}, 0.0);
  expectVecNear(hits.hits[1].normalModel, {0, 0, -1}, 0.0);
  // Diagonal ray entering through x = -1.
  const ShapeHits side = intersectCube({.size = 2.0f}, Ray{{-3.0, 0.0, 0.5}, {1.0, 0.0, -0.1}}, 0.0, 100.0);
  ASSERT_EQ(side.count, 2);
  EXPECT_DOUBLE_EQ(side.hits[0].t, 2.0);
  expectVecNear(side.hits[0].normalModel, {-1, 0, 0}, 0.0);
  EXPECT_EQ(intersectCube({.size = 2.0f}, Ray{{1.5, 0.0, 3.0}, {0.0, 0.0, -1.0}}, 0.0, 100.0).count, 0);
}

TEST(IntersectPlane, InsideTheSquareOnly) {
  const ShapeHits hits = intersectPlane({.size = 2.0f}, Ray{{0.5, -1.0, 2.0}, {0.0, 0.0, -4.0}}, 0.0, 1.0);
  ASSERT_EQ(hits.count, 1);
  EXPECT_DOUBLE_EQ(hits.hits[0].t, 0.5);
  expectVecNear(hits.hits[0].normalModel, {0, 0, 1}, 0.0);  // edge x = -1 included
  EXPECT_EQ(intersectPlane({.size = 2.0f}, Ray{{0.5, -1.0 - 1e-12, 2.0}, {0.0, 0.0, -4.0}}, 0.0, 1.0).count, 0);
  EXPECT_EQ(intersectPlane({.size = 2.0f}, Ray{{0.0, 0.0, 2.0}, {1.0, 0.0, 0.0}}, 0.0, 1.0).count, 0);  // edge-on
}

TEST(IntersectTorus, FourCrossingsAlongTheAxisOfSymmetryPlane) {
  const scenes::TorusParams torus{.majorRadius = 1.0f, .minorRadius = 0.25f};
  const ShapeHits hits = intersectTorus(torus, Ray{{-5.0, 0.0, 0.0}, {1.0, 0.0, 0.0}}, 0.0, 100.0);
  ASSERT_EQ(hits.count, 4);
  const double expected[4] = {3.75, 4.25, 5.75, 6.25};
  const double normalX[4] = {-1, 1, -1, 1};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(hits.hits[std::size_t(i)].t, expected[i], 1e-14);
    expectVecNear(hits.hits[std::size_t(i)].normalModel, {normalX[i], 0, 0}, 1e-12);
  }
  // Straight down through the tube at x = 1: z = +-r.
  const ShapeHits down = intersectTorus(torus, Ray{{1.0, 0.0, 5.0}, {0.0, 0.0, -1.0}}, 0.0, 100.0);
  ASSERT_EQ(down.count, 2);
  EXPECT_NEAR(down.hits[0].t, 4.75, 1e-14);
  EXPECT_NEAR(down.hits[1].t, 5.25, 1e-14);
  // Through the hole: no crossing.
  EXPECT_EQ(intersectTorus(torus, Ray{{0.0, 0.0, 5.0}, {0.0, 0.0, -1.0}}, 0.0, 100.0).count, 0);
}

TEST(IntersectTorus, RandomRaysLandOnTheSurface) {
  // Every crossing of many random rays satisfies the torus's distance
  // equation sqrt((rho - R)^2 + z^2) = r to ~1e-14, its normal is the
  // gradient direction, and the count is even from outside the solid, odd
  // from inside it (every crossing alternates in/out).
  const scenes::TorusParams torus{.majorRadius = 1.0f, .minorRadius = 0.3f};
  const double bigR = torus.majorRadius, smallR = torus.minorRadius;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hitsSeen = 0;
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const glm::dvec3 origin(4 * u(rng), 4 * u(rng), 4 * u(rng));
    const glm::dvec3 target(1.3 * u(rng), 1.3 * u(rng), 0.35 * u(rng));
    const Ray ray{origin, (target - origin) * (0.5 + u(rng) + 1.0)};
    const ShapeHits hits = intersectTorus(torus, ray, 0.0, 1e9);
    const bool inside = std::hypot(std::hypot(origin.x, origin.y) - bigR, origin.z) < smallR;
    EXPECT_EQ(hits.count % 2, inside ? 1 : 0) << i;
    for (int h = 0; h < hits.count; ++h) {
      const ShapeHit& hit = hits.hits[std::size_t(h)];
      const glm::dvec3 p = ray.origin + hit.t * ray.direction;
      const double rho = std::hypot(p.x, p.y);
      const double distance = std::hypot(rho - bigR, p.z) - smallR;
      worst = std::max(worst, std::abs(distance));
      const glm::dvec3 gradient = glm::normalize(glm::dvec3(p.x * (rho - bigR) / rho, p.y * (rho - bigR) / rho, p.z));
      EXPECT_GT(glm::dot(gradient, hit.normalModel), 1.0 - 1e-12);
      if (h > 0) {
        EXPECT_GE(hit.t, hits.hits[std::size_t(h - 1)].t);
      }
      ++hitsSeen;
    }
  }
  std::printf("[ torus ] %d crossings, worst |distance to the surface| %.2e\n", hitsSeen, worst);
  EXPECT_GT(hitsSeen, 10000);
  EXPECT_LT(worst, 1e-13) << "worst |distance to the surface|";
}

}  // namespace
}  // namespace tessera::reference
