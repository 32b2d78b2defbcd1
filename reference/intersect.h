// intersect.h — exact ray intersection with Tessera's procedural shapes, in
// double, in each shape's model frame (the frame scenes/shapes.h builds the
// meshes in): the lecture's sphere of radius r about the origin, the cube of
// edge `size` about the origin, the square plane z = 0 of edge `size`, and
// the torus about the z axis.
// Input: a model-frame ray o + t d (d need not be unit; t is returned in the
// same parameter, so hits of differently transformed objects compare
// directly) and a range [tMin, tMax]. Output: every crossing of the surface
// in the range, ascending in t, each with the unit OUTWARD normal (for the
// plane: +z, the side its mesh winds counter-clockwise).
// Does not: decide facing or culling (that needs the camera; see
// truth_renderer.cpp), shade, or transform.
#pragma once

#include <array>

#include <glm/vec3.hpp>

#include "scenes/shapes.h"

namespace tessera::reference {

struct Ray {
  glm::dvec3 origin;
  glm::dvec3 direction;  // non-zero; any length
};

struct ShapeHit {
  double t = 0;
  glm::dvec3 normalModel{0.0};  // unit, outward
};

// At most four crossings: a quartic (torus) has four roots.
struct ShapeHits {
  std::array<ShapeHit, 4> hits;
  int count = 0;
  void add(double t, const glm::dvec3& normal) { hits[std::size_t(count++)] = {t, normal}; }
};

// Sphere |p| = r. Roots of |o + t d|^2 = r^2 in the form of Ray Tracing Gems
// (Haines et al., ch. 7, "Precision improvements for ray/sphere
// intersection"): the discriminant from the ray's closest approach to the
// centre, and the two roots as c/q and q/a, so neither suffers cancellation.
ShapeHits intersectSphere(const scenes::SphereParams& sphere, const Ray& ray, double tMin, double tMax);

// Cube |x|, |y|, |z| <= size/2: the slab method; the normal is the face's
// axis (at an edge or corner, the axis of the last slab entered / first left).
ShapeHits intersectCube(const scenes::CubeParams& cube, const Ray& ray, double tMin, double tMax);

// Square |x|, |y| <= size/2 in z = 0 (edges included). A ray in the plane
// (d.z == 0) does not hit it: the square has no area seen edge-on.
ShapeHits intersectPlane(const scenes::PlaneParams& plane, const Ray& ray, double tMin, double tMax);

// Torus (|p|^2 + R^2 - r^2)^2 = 4 R^2 (x^2 + y^2). The ray is first clipped to
// the bounding sphere |p| <= R + r and re-based at its entry point with a unit
// direction, which keeps the quartic's coefficients O((R + r)^4) and its
// parameter in [0, 2(R + r)]. The real roots are then isolated exactly by the
// derivative sequence (the roots of p'' bracket those of p', whose roots
// bracket those of p, so p is monotone between consecutive brackets) and each
// is found by safeguarded Newton iteration inside its bracket, to full double
// precision. A double root (a ray exactly tangent to the tube) is found only
// when p is exactly 0 at a critical point: grazing rays can miss by ~1e-8
// units, which affects only silhouette coverage at that scale.
ShapeHits intersectTorus(const scenes::TorusParams& torus, const Ray& ray, double tMin, double tMax);

// Real roots of c[0] + c[1] s + ... + c[degree] s^degree in [lo, hi],
// ascending, by the derivative sequence above; returns their count (at most
// `degree`, written to roots[0..]). degree 1..4, c[degree] != 0.
int polynomialRoots(const double* c, int degree, double lo, double hi, double* roots);

}  // namespace tessera::reference
