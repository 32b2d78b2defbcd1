#include "raster/setup.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tessera::raster {

namespace {

// A corner of the triangle being set up: snapped position, what the snap
// removed (SnappedVertex::dx, dy), 1/w, window depth and its varyings.
struct Corner {
  std::int64_t x, y;
  float dx, dy;
  float invW, zWindow;
  const float* varyings;
};

// Largest |G_j . d_k| (below) for which the corners' varyings are moved to
// the unsnapped planes: the snap moved corner k by that many times the
// triangle's height over edge j. Triangles seen edge-on are far thinner than
// the snap (at a sphere's silhouette, 1024 x 2048 facets at 480 x 360 are
// about 1/2000 pixel thick: shifts of 5 and more), and their planes are what
// the silhouette's pixels need: a limit of 1/4 left the worst pixels of the
// accuracy scenes where they were (issue 25). Above 64 the triangle is
// thinner than 2^-8.5 / 64 = 4e-5 pixel, about the float rounding of a
// window coordinate near 500 pixels: its unsnapped plane is rounding noise,
// so such slivers keep the vertex values.
constexpr double kMaxPlaneShift = 64.0;

// The attribute planes of setup.h. With lambda'_j the barycentrics of the
// unsnapped triangle U (corners U_k = S_k + d_k, S_k snapped), affine in
// screen space with gradient G_j = (a'_j, b'_j) / (2 area'), the snapped
// corners have lambda'_j(S_k) = delta_jk - G_j . d_k =: M_jk, and every
// point P = sum_k lambda_k(P) S_k of the plane (lambda the snapped
// barycentrics) has lambda'(P) = M lambda(P). Perspective-correct
// interpolation over U is v(P) = sum_j lambda'_j q_j v_j / sum_j lambda'_j q_j
// with q = 1/w; substituting, it is the pipeline's formula over the snapped
// weights (interpolation.h) with corner values
//   q~_k = sum_j M_jk q_j   (U's 1/w plane at S_k)  and
//   v~_k = sum_j M_jk q_j v_j / q~_k.
// M and q~ in double (q~ rounded once to float), v~ as v_k plus a float
// correction (below). Where all three v_j are equal v~_k is exactly v_j, and
// q~ rounds back to q (within 2^-50 relative), so constant varyings and the
// orthographic 1/w keep their bits;
// corners that did not move (d = 0, all three) keep every bit. Depends only
// on the triangle's corners, in the scalar code compiled once: the same on
// every target, thread count and tile size. Appends the three corners'
// varyings to `varyings` and writes the 1/w values to invW.
void appendUnsnappedPlanes(const Corner (&p)[3], int varyingFloats, float (&invW)[3], std::vector<float>& varyings) {
  auto keepVertexValues = [&] {
    for (int k = 0; k < 3; ++k) {
      invW[k] = p[k].invW;
      varyings.insert(varyings.end(), p[k].varyings, p[k].varyings + varyingFloats);
    }
  };
  if (p[0].dx == 0.0f && p[0].dy == 0.0f && p[1].dx == 0.0f && p[1].dy == 0.0f && p[2].dx == 0.0f &&
      p[2].dy == 0.0f) {
    keepVertexValues();
    return;
  }
  // Unsnapped corners relative to snapped corner 0, in 1/256 pixel: integer
  // differences below 2^24 plus |d| <= 1/2, exact in double.
  double ux[3], uy[3];
  for (int k = 0; k < 3; ++k) {
    ux[k] = double(p[k].x - p[0].x) + double(p[k].dx);
    uy[k] = double(p[k].y - p[0].y) + double(p[k].dy);
  }
  // U's edge j, opposite corner j, oriented as makeEdge orients the snapped one.
  constexpr int kFrom[3] = {1, 2, 0}, kTo[3] = {2, 0, 1};
  double a[3], b[3];
  for (int j = 0; j < 3; ++j) {
    a[j] = uy[kFrom[j]] - uy[kTo[j]];
    b[j] = ux[kTo[j]] - ux[kFrom[j]];
  }
  const double doubleArea = a[0] * (ux[0] - ux[1]) + b[0] * (uy[0] - uy[1]);  // E'_0 at U_0
  if (!(doubleArea > 0.0)) {  // U degenerate or wound the other way: no planes to extrapolate
    keepVertexValues();
    return;
  }
  const double inverseArea = 1.0 / doubleArea;
  double m[3][3];  // m[j][k] = lambda'_j(S_k)
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 3; ++k) {
      const double shift = (a[j] * double(p[k].dx) + b[j] * double(p[k].dy)) * inverseArea;
      if (!(std::abs(shift) <= kMaxPlaneShift)) {
        keepVertexValues();
        return;
      }
      m[j][k] = (j == k ? 1.0 : 0.0) - shift;
    }
  }
  double weight[3][3];  // weight[k][j] = M_jk q_j / q~_k, summing to 1 over j
  for (int k = 0; k < 3; ++k) {
    double q = 0.0;
    for (int j = 0; j < 3; ++j) q += m[j][k] * double(p[j].invW);
    // 1/w > 0 at every corner inside the clip volume; a steep 1/w plane
    // extrapolated past a corner could reach 0 (a sliver near the eye).
    if (!(q > 0.0) || !std::isfinite(q) || !(float(q) > 0.0f)) {
      keepVertexValues();
      return;
    }
    invW[k] = float(q);
    const double inverseQ = 1.0 / q;
    for (int j = 0; j < 3; ++j) weight[k][j] = m[j][k] * double(p[j].invW) * inverseQ;
  }
  // v~_k = v_k + sum_{j != k} weight[k][j] (v_j - v_k), in float: the
  // correction is small next to v_k (the weights are the snap's shift), so
  // its rounding stays far below half an ulp of v_k, and where the values are
  // equal their difference is exactly 0. The same result to the last bit or
  // so as the sum in double, at a third of its cost per varying (measured:
  // the double loop was most of the setup's extra time on Phong meshes).
  const std::size_t first = varyings.size();
  varyings.resize(first + 3 * std::size_t(varyingFloats));
  float* out = varyings.data() + first;
  for (int k = 0; k < 3; ++k) {
    const int a = k == 2 ? 0 : k + 1, b = k == 0 ? 2 : k - 1;
    const float toA = float(weight[k][a]), toB = float(weight[k][b]);
    const float *own = p[k].varyings, *va = p[a].varyings, *vb = p[b].varyings;
    for (int i = 0; i < varyingFloats; ++i) out[i] = own[i] + (toA * (va[i] - own[i]) + toB * (vb[i] - own[i]));
    out += varyingFloats;
  }
}

// Edge from vertex i to vertex j of a triangle wound so that E > 0 inside
// (clockwise on screen in y-down coordinates).
template <class Corner>
EdgeFunction makeEdge(const Corner& i, const Corner& j) {
  EdgeFunction e;
  e.a = std::int32_t(i.y - j.y);  // |a|, |b| < 2^24 (setup.h)
  e.b = std::int32_t(j.x - i.x);
  e.c = -(e.a * i.x + e.b * i.y);
  return e;
}

// Largest pixel-centre box (in pixels) whose centres setup tests one by one
// for coverage. Most kept triangles of a dense mesh are smaller than a pixel
// and their box holds one to four centres, none of them covered (the
// 4.2M-triangle sphere at 1080p keeps 1.04M triangles that shade 356k
// fragments): dropping those here saves their attribute planes, binning and
// pass 1. Sixteen tests of three edges cost less than the planes alone.
constexpr std::int64_t kMaxCentresTestedAtSetup = 16;

// Whether some pixel centre of `box` is covered: E > threshold for all three
// edges, exactly coverage.h's rule (its "covered set"), so a triangle for
// which this is false writes no fragment in any pass. Boxes above
// kMaxCentresTestedAtSetup centres count as covering one.
bool coversSomeCentre(const EdgeFunction (&edge)[3], const PixelCentreBox& box) {
  if ((box.maxX - box.minX + 1) * (box.maxY - box.minY + 1) > kMaxCentresTestedAtSetup) return true;
  const std::int64_t t0 = edge[0].threshold(), t1 = edge[1].threshold(), t2 = edge[2].threshold();
  for (std::int64_t py = box.minY; py <= box.maxY; ++py) {
    const std::int64_t y = py * kSubpixelOne + kSubpixelHalf;
    for (std::int64_t px = box.minX; px <= box.maxX; ++px) {
      const std::int64_t x = px * kSubpixelOne + kSubpixelHalf;
      if (edge[0].at(x, y) > t0 && edge[1].at(x, y) > t1 && edge[2].at(x, y) > t2) return true;
    }
  }
  return false;
}

}  // namespace

SnappedVertex snapVertex(const float* v, const Viewport& viewport) {
  const WindowPosition p = windowPosition(v, viewport);
  const double xWindow = p.x, yWindow = p.y, invW = p.invW, zNdc = p.zNdc;
  // Rounded on the 2^-B grid (setup.h), then in 1/256 units: the scale is a
  // power of two (exact), and |x|, |y| < 2^23 inside the guard band (bit
  // budget above) on either grid, so int32 holds them.
  const double grid = double(std::int64_t(1) << viewport.subpixelBits);
  const std::int64_t step = std::int64_t(1) << (kSubpixelBits - viewport.subpixelBits);
  const std::int64_t x = roundHalfAwayFromZero(xWindow * grid) * step, y = roundHalfAwayFromZero(yWindow * grid) * step;
  const double xFixed = xWindow * double(kSubpixelOne), yFixed = yWindow * double(kSubpixelOne);
  return {std::int32_t(x),
          std::int32_t(y),
          float(invW),
          float(viewport.depthRange == ClipDepthRange::ZeroToOne ? zNdc : zNdc * 0.5 + 0.5),
          float(xFixed - double(x)),
          float(yFixed - double(y))};
}

void setupTriangle(const float* v0, const float* v1, const float* v2, int varyingFloats, const Viewport& viewport,
                   CullMode cull, std::uint32_t primitiveId, SetupChunk& out) {
  const SnappedVertex snapped[3] = {snapVertex(v0, viewport), snapVertex(v1, viewport), snapVertex(v2, viewport)};
  const float* const varyings[3] = {v0 + 4, v1 + 4, v2 + 4};
  setupSnappedTriangle(snapped, varyings, varyingFloats, viewport, cull, primitiveId, out);
}

void setupSnappedTriangle(const SnappedVertex (&snapped)[3], const float* const (&varyings)[3], int varyingFloats,
                          const Viewport& viewport, CullMode cull, std::uint32_t primitiveId, SetupChunk& out) {
  // The tests of snappedTriangleKept, in its order (the pipeline may run it first).
  const std::int64_t doubleArea = snappedDoubleArea(snapped[0], snapped[1], snapped[2]);
  if (doubleArea == 0) return;  // degenerate after snapping: covers nothing
  const bool frontFacing = doubleArea < 0;
  if ((cull == CullMode::Back && !frontFacing) || (cull == CullMode::Front && frontFacing)) return;
  const PixelCentreBox box = pixelCentreBox(snapped[0], snapped[1], snapped[2], viewport);
  if (box.empty()) return;  // no pixel centre inside the extent
  const std::int64_t minX = box.minX, maxX = box.maxX, minY = box.minY, maxY = box.maxY;

  Corner p[3];
  for (int k = 0; k < 3; ++k) {
    p[k] = {snapped[k].x, snapped[k].y, snapped[k].dx, snapped[k].dy, snapped[k].invW, snapped[k].zWindow,
            varyings[k]};
  }
  if (frontFacing) std::swap(p[1], p[2]);  // make E > 0 inside for every edge

  SetupTriangle t;
  t.edge[0] = makeEdge(p[1], p[2]);
  t.edge[1] = makeEdge(p[2], p[0]);
  t.edge[2] = makeEdge(p[0], p[1]);
  if (!coversSomeCentre(t.edge, box)) return;  // between pixel centres: no fragment anywhere
  t.invDoubleArea = float(1.0 / double(std::abs(doubleArea)));
  for (int k = 0; k < 3; ++k) t.zWindow[k] = p[k].zWindow;
  const float z0 = p[0].zWindow, z1 = p[1].zWindow, z2 = p[2].zWindow;
  const float lowest = z0 >= 0.0f && z1 >= 0.0f && z2 >= 0.0f ? std::min({z0, z1, z2})
                                                              : -std::numeric_limits<float>::infinity();
  if (lowest < out.lowestDepth) out.lowestDepth = lowest;
  t.minX = int(minX);
  t.maxX = int(maxX);
  t.minY = int(minY);
  t.maxY = int(maxY);
  t.primitiveId = primitiveId;
  t.frontFacing = frontFacing;
  t.blockEdges32 = true;
  for (const EdgeFunction& e : t.edge) {
    if (std::abs(std::int64_t(e.a)) + std::abs(std::int64_t(e.b)) >= kBlockEdgeLimit32) t.blockEdges32 = false;
  }
  appendUnsnappedPlanes(p, varyingFloats, t.invW, out.varyings);
  out.triangles.push_back(t);
}

}  // namespace tessera::raster
