#include "raster/clip.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace tessera::raster {

ClipScratch::ClipScratch(int varyingFloats)
    : stride_(4 + varyingFloats), storage_(std::size_t(kClipScratchSlots) * std::size_t(4 + varyingFloats)) {}

namespace {

constexpr int kPlaneCount = 6;

// Signed distance-like value of a vertex to each plane; inside when >= 0.
struct Planes {
  float gx, gy;  // guard-band factors: |x| <= gx w, |y| <= gy w
  bool zeroToOne;  // near plane z >= 0 (ClipDepthRange::ZeroToOne) instead of z >= -w
  float distance(int plane, const float* v) const {
    const float x = v[0], y = v[1], z = v[2], w = v[3];
    switch (plane) {
      case 0: return zeroToOne ? z : w + z;  // near:  z >= -w, or z >= 0
      case 1: return w - z;        // far:   z <=  w
      case 2: return gx * w - x;   // right guard band
      case 3: return gx * w + x;   // left guard band
      case 4: return gy * w - y;   // top guard band (NDC y up)
      default: return gy * w + y;  // bottom guard band
    }
  }
  unsigned outcode(const float* v) const {
    unsigned code = 0;
    for (int p = 0; p < kPlaneCount; ++p) code |= (distance(p, v) < 0.0f ? 1u : 0u) << p;
    return code;
  }
};

// The point where the edge from `inside` to `outside` crosses plane p,
// written to v (all `stride` floats).
//
// In double, with the plane coordinate set exactly: the cut point of a
// guard-band plane is often far nearer the viewport than both ends of the
// edge (a triangle whose corners lie 1e10 or 1e30 away, covering the
// screen), so it is a small difference of large values. In float that
// cancellation left errors of |coordinate| * 2^-24, larger than the guard
// band itself from about 1e10 on: a whole-screen triangle at 1e20 lost the
// top half of the image (the cut of (g, -1e20) -> (g, 1e20) landed at y = 0).
// The distances and t in double are exact to 2^-53 relative (g w is a
// product of two floats, exact in double); the lerp errs by at most
// |coordinate| * 2^-53 along the plane. Across the plane there is no error
// at all: x = +-g w (or y) by construction, so the clipped polygon always
// stays within the guard band (the bound setup.h's fixed point needs) and
// a polygon that covers the band covers it exactly. For the cuts of
// ordinary triangles (ends within ~1e6 of the viewport) the float result
// and this one agree to the last bit or round differently by an ulp.
void cut(const Planes& planes, int p, const float* inside, const float* outside, int stride, float* v) {
  auto distance = [&](const float* u) {
    const double x = u[0], y = u[1], z = u[2], w = u[3];
    switch (p) {
      case 0: return planes.zeroToOne ? z : w + z;
      case 1: return w - z;
      case 2: return double(planes.gx) * w - x;
      case 3: return double(planes.gx) * w + x;
      case 4: return double(planes.gy) * w - y;
      default: return double(planes.gy) * w + y;
    }
  };
  const double di = distance(inside), dout = distance(outside);
  // The float outcodes put inside at >= 0 and outside below 0; in double a
  // tie can land either side, so clamp t to the edge.
  const double t = di - dout > 0.0 ? std::clamp(di / (di - dout), 0.0, 1.0) : 0.0;
  for (int j = 0; j < stride; ++j) v[j] = float(double(inside[j]) + t * (double(outside[j]) - double(inside[j])));
  if (p >= 2) {
    const int axis = p < 4 ? 0 : 1;
    const float g = p < 4 ? planes.gx : planes.gy;
    v[axis] = (p % 2 == 0 ? g : -g) * v[3];
  }
}

bool finitePosition(const float* v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]);
}

}  // namespace

int clipToPolygon(const float* const corners[3], const Viewport& viewport, ClipScratch& scratch,
                  const float* polygon[kMaxPolygonVertices]) {
  for (int k = 0; k < 3; ++k) {
    if (!finitePosition(corners[k])) return 0;
  }
  // x_win = (x_ndc + 1) W / 2 stays within kGuardBandPixels of W / 2 when
  // |x_ndc| <= 2 kGuardBandPixels / W.
  const Planes planes{2.0f * float(kGuardBandPixels) / float(viewport.width),
                      2.0f * float(kGuardBandPixels) / float(viewport.height),
                      viewport.depthRange == ClipDepthRange::ZeroToOne};
  const unsigned c0 = planes.outcode(corners[0]), c1 = planes.outcode(corners[1]), c2 = planes.outcode(corners[2]);
  if ((c0 & c1 & c2) != 0) return 0;  // wholly outside one plane (behind the eye, beyond far, ...)
  if ((c0 | c1 | c2) == 0) {          // wholly inside: the common case, no copies
    for (int k = 0; k < 3; ++k) polygon[k] = corners[k];
    return corners[0][3] > 0.0f && corners[1][3] > 0.0f && corners[2][3] > 0.0f ? 3 : 0;
  }

  // Sutherland-Hodgman against each plane the triangle straddles, ping-ponging
  // between two slot ranges of the scratch.
  const int stride = scratch.stride();
  const float* in[kMaxPolygonVertices];
  int n = 3;
  for (int k = 0; k < 3; ++k) in[k] = corners[k];
  int nextSlotBase = 0;
  const unsigned straddled = c0 | c1 | c2;
  for (int p = 0; p < kPlaneCount; ++p) {
    if (!(straddled & (1u << p))) continue;
    // Every output vertex is written into this plane's slot range (kept ones
    // copied), so the other range, read as input, is never overwritten.
    const float* out[kMaxPolygonVertices];
    int m = 0;
    auto emit = [&](const float* src) {
      float* v = scratch.vertex(nextSlotBase + m);
      std::memcpy(v, src, sizeof(float) * std::size_t(stride));
      out[m++] = v;
    };
    for (int i = 0; i < n; ++i) {
      const float* a = in[i];
      const float* b = in[(i + 1) % n];
      const float da = planes.distance(p, a), db = planes.distance(p, b);
      if (da >= 0.0f) emit(a);
      if ((da >= 0.0f) != (db >= 0.0f)) {
        // Interpolate always from the inside vertex towards the outside one,
        // so an edge shared by two triangles is cut at the bit-identical point
        // whichever direction each triangle walks it (watertight clipping).
        const float* inside = da >= 0.0f ? a : b;
        const float* outside = da >= 0.0f ? b : a;
        float* v = scratch.vertex(nextSlotBase + m);
        cut(planes, p, inside, outside, stride, v);
        out[m++] = v;
      }
    }
    n = m;
    if (n < 3) return 0;
    for (int i = 0; i < n; ++i) in[i] = out[i];
    nextSlotBase = nextSlotBase == 0 ? kMaxPolygonVertices : 0;
  }
  for (int i = 0; i < n; ++i) {
    if (!(in[i][3] > 0.0f)) return 0;
    polygon[i] = in[i];
  }
  return n;
}

}  // namespace tessera::raster
