// intersect.cpp — exact ray/shape intersection in double; see intersect.h.
#include "reference/intersect.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace tessera::reference {
namespace {

void addIfInRange(ShapeHits& hits, double t, const Ray& ray, double tMin, double tMax, auto normalAt) {
  if (t >= tMin && t <= tMax) hits.add(t, normalAt(ray.origin + t * ray.direction));
}

// Horner evaluation of p and p' at x.
void evaluate(const double* c, int degree, double x, double& p, double& dp) {
  p = c[degree];
  dp = 0.0;
  for (int i = degree - 1; i >= 0; --i) {
    dp = dp * x + p;
    p = p * x + c[i];
  }
}

double evaluate(const double* c, int degree, double x) {
  double p = c[degree];
  for (int i = degree - 1; i >= 0; --i) p = p * x + c[i];
  return p;
}

// The root of a polynomial that is monotone on [lo, hi] with p(lo) = pLo and
// p(hi) of the opposite sign (both non-zero). Newton steps that stay strictly
// inside the bracket, bisection otherwise; the bracket shrinks every step, so
// this ends when no double lies strictly between its ends (or p is exactly 0).
double solveMonotone(const double* c, int degree, double lo, double hi, double pLo) {
  const bool negativeAtLo = pLo < 0.0;
  double x = 0.5 * (lo + hi);
  for (int iteration = 0; iteration < 2200; ++iteration) {  // 2200 > 2 * 1075 bisections: any double range
    double p, dp;
    evaluate(c, degree, x, p, dp);
    if (p == 0.0) return x;
    if ((p < 0.0) == negativeAtLo) {
      lo = x;
    } else {
      hi = x;
    }
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) return x;  // lo and hi are adjacent doubles
    double next = x - p / dp;
    if (!(next > lo && next < hi)) next = mid;  // also catches dp == 0 (NaN or inf step)
    if (next == x) return x;                   // Newton has converged to a fixed point
    x = next;
  }
  return x;
}

}  // namespace

int polynomialRoots(const double* c, int degree, double lo, double hi, double* roots) {
  if (!(lo <= hi)) return 0;
  if (degree == 1) {
    const double root = -c[0] / c[1];
    if (root >= lo && root <= hi) {
      roots[0] = root;
      return 1;
    }
    return 0;
  }
  // The critical points split [lo, hi] into pieces on which p is monotone.
  double derivative[4];
  for (int i = 0; i < degree; ++i) derivative[i] = double(i + 1) * c[i + 1];
  double bounds[6];
  bounds[0] = lo;
  const int critical = polynomialRoots(derivative, degree - 1, lo, hi, bounds + 1);
  bounds[critical + 1] = hi;
  int count = 0;
  auto add = [&](double root) {
    if (count == 0 || roots[count - 1] != root) roots[count++] = root;
  };
  for (int piece = 0; piece <= critical; ++piece) {
    const double a = bounds[piece], b = bounds[piece + 1];
    const double pa = evaluate(c, degree, a), pb = evaluate(c, degree, b);
    if (pa == 0.0) {
      add(a);
    } else if (pb != 0.0 && (pa < 0.0) != (pb < 0.0)) {
      add(solveMonotone(c, degree, a, b, pa));
    }
  }
  if (evaluate(c, degree, hi) == 0.0) add(hi);
  return count;
}

ShapeHits intersectSphere(const scenes::SphereParams& sphere, const Ray& ray, double tMin, double tMax) {
  ShapeHits hits;
  const double r = sphere.radius;
  const double length = glm::length(ray.direction);
  const glm::dvec3 unit = ray.direction / length;
  // Closest approach to the centre at s = -(o . D) along the unit direction;
  // the squared half-chord h^2 = r^2 - |o + s D|^2 is accurate even when the
  // origin is far from the sphere (no b^2 - 4ac cancellation).
  const double sClosest = -glm::dot(ray.origin, unit);
  const glm::dvec3 closest = ray.origin + sClosest * unit;
  const double halfChordSquared = r * r - glm::dot(closest, closest);
  if (halfChordSquared < 0.0) return hits;
  const double c = glm::dot(ray.origin, ray.origin) - r * r;
  const double q = sClosest + std::copysign(std::sqrt(halfChordSquared), sClosest);
  double s0, s1;
  if (q == 0.0) {
    s0 = s1 = 0.0;  // origin on the sphere, ray tangent there
  } else {
    s0 = c / q;
    s1 = q;
    if (s0 > s1) std::swap(s0, s1);
  }
  auto normalAt = [](const glm::dvec3& p) { return glm::normalize(p); };
  addIfInRange(hits, s0 / length, ray, tMin, tMax, normalAt);
  if (s1 != s0) addIfInRange(hits, s1 / length, ray, tMin, tMax, normalAt);
  return hits;
}

ShapeHits intersectCube(const scenes::CubeParams& cube, const Ray& ray, double tMin, double tMax) {
  ShapeHits hits;
  const double h = 0.5 * double(cube.size);
  double tEnter = -std::numeric_limits<double>::infinity(), tExit = std::numeric_limits<double>::infinity();
  int enterAxis = -1, exitAxis = -1;
  for (int axis = 0; axis < 3; ++axis) {
    const double o = ray.origin[axis], d = ray.direction[axis];
    if (d == 0.0) {
      if (o < -h || o > h) return hits;  // parallel to the slab and outside it
      continue;
    }
    double t0 = (-h - o) / d, t1 = (h - o) / d;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > tEnter) {
      tEnter = t0;
      enterAxis = axis;
    }
    if (t1 < tExit) {
      tExit = t1;
      exitAxis = axis;
    }
  }
  if (enterAxis < 0 || exitAxis < 0 || tEnter > tExit) return hits;
  glm::dvec3 enterNormal(0.0), exitNormal(0.0);
  enterNormal[enterAxis] = ray.direction[enterAxis] > 0.0 ? -1.0 : 1.0;  // the face the ray comes through
  exitNormal[exitAxis] = ray.direction[exitAxis] > 0.0 ? 1.0 : -1.0;
  if (tEnter >= tMin && tEnter <= tMax) hits.add(tEnter, enterNormal);
  if (tExit != tEnter && tExit >= tMin && tExit <= tMax) hits.add(tExit, exitNormal);
  return hits;
}

ShapeHits intersectPlane(const scenes::PlaneParams& plane, const Ray& ray, double tMin, double tMax) {
  ShapeHits hits;
  if (ray.direction.z == 0.0) return hits;
  const double t = -ray.origin.z / ray.direction.z;
  if (!(t >= tMin && t <= tMax)) return hits;
  const double h = 0.5 * double(plane.size);
  const double x = ray.origin.x + t * ray.direction.x, y = ray.origin.y + t * ray.direction.y;
  if (std::abs(x) <= h && std::abs(y) <= h) hits.add(t, glm::dvec3(0.0, 0.0, 1.0));
  return hits;
}

ShapeHits intersectTorus(const scenes::TorusParams& torus, const Ray& ray, double tMin, double tMax) {
  ShapeHits hits;
  const double bigR = torus.majorRadius, smallR = torus.minorRadius;
  const double length = glm::length(ray.direction);
  const glm::dvec3 unit = ray.direction / length;

  // Bounding sphere |p| <= R + r, as for the sphere above.
  const double bound = bigR + smallR;
  const double sClosest = -glm::dot(ray.origin, unit);
  const glm::dvec3 closest = ray.origin + sClosest * unit;
  const double halfChordSquared = bound * bound - glm::dot(closest, closest);
  if (!(halfChordSquared > 0.0)) return hits;
  const double halfChord = std::sqrt(halfChordSquared);
  const double sEntry = sClosest - halfChord;
  const double lo = std::max(sEntry, tMin * length), hi = std::min(sClosest + halfChord, tMax * length);
  if (lo > hi) return hits;

  // p(u) = O + u D with O the bounding-sphere entry point:
  // Q(u) = |p|^2 + R^2 - r^2 = dd u^2 + 2 e u + k, and the torus is
  // Q^2 - 4 R^2 (p_x^2 + p_y^2) = 0.
  const glm::dvec3 base = ray.origin + sEntry * unit;
  const double dd = glm::dot(unit, unit);
  const double e = glm::dot(base, unit);
  const double k = glm::dot(base, base) + bigR * bigR - smallR * smallR;
  const double a = unit.x * unit.x + unit.y * unit.y;
  const double b = base.x * unit.x + base.y * unit.y;
  const double cc = base.x * base.x + base.y * base.y;
  const double fourR2 = 4.0 * bigR * bigR;
  const double coefficients[5] = {
      k * k - fourR2 * cc,
      4.0 * e * k - 2.0 * fourR2 * b,
      4.0 * e * e + 2.0 * dd * k - fourR2 * a,
      4.0 * dd * e,
      dd * dd,
  };
  double roots[4];
  const int count = polynomialRoots(coefficients, 4, lo - sEntry, hi - sEntry, roots);
  for (int i = 0; i < count; ++i) {
    const glm::dvec3 p = base + roots[i] * unit;
    // Outward tube normal: from the nearest point of the tube's centre circle.
    const double rho = std::sqrt(p.x * p.x + p.y * p.y);  // > R - r > 0 on the surface
    const glm::dvec3 centre(bigR * p.x / rho, bigR * p.y / rho, 0.0);
    hits.add((sEntry + roots[i]) / length, glm::normalize(p - centre));
  }
  return hits;
}

}  // namespace tessera::reference
