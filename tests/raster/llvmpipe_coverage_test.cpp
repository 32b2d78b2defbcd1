// Coverage compared pixel for pixel with Mesa's llvmpipe through OSMesa
// (legacy GL, identity matrices, flat colour = triangle index + 1, no depth).
// Vertices lie on the 1/256 grid of a power-of-two framebuffer, so NDC, both
// viewport transforms and both snaps are exact and identical.
//
// Finding (Mesa 22/23 llvmpipe, Debian 12): llvmpipe applies the same rule
// (8 sub-pixel bits, centres at +1/2, top-left) but in GL window coordinates,
// whose y counts up from the bottom row: Mesa's state tracker selects
// llvmpipe's "bottom edge rule" for window-system (y-0-top) framebuffers such
// as OSMesa's, so that the rule is top-left in GL's own y-up frame. Seen in
// Tessera's y-down image, centres lying exactly on a horizontal edge are
// therefore assigned the other way (bottom edges inclusive, top edges not);
// vertical and slanted edges agree. Equivalently and exactly: llvmpipe's
// buffer, in its bottom-up row order, equals Tessera's rendering of the same
// triangles mirrored vertically (y_ndc -> -y_ndc). The tests assert both.
#if TESSERA_HAVE_OSMESA

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster/draw.h"
#include "tests/support/raster_harness.h"
#include "tests/support/reference_raster.h"
#include "tests/support/test_shaders.h"

#if defined(__SANITIZE_ADDRESS__)
// Mesa's OSMesa keeps small allocations it never frees (seen with Debian 12's
// libOSMesa.so.8: 16 + 304 bytes per process from inside the library, even
// with the context kept alive). Suppress leaks whose stack lies in that
// library only, so the asan-ubsan build still reports every leak of ours.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
#endif

namespace tessera::testing {
namespace {

constexpr int kW = 128, kH = 64;  // powers of two: NDC = 2 x / W - 1 is exact in float

// An OSMesa RGBA8 context on llvmpipe. ok() is false when it cannot be made.
class LlvmpipeContext {
 public:
  LlvmpipeContext() : pixels_(std::size_t(kW) * kH * 4) {
    setenv("GALLIUM_DRIVER", "llvmpipe", 1);  // must precede context creation
    ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    if (ctx_ == nullptr || !OSMesaMakeCurrent(ctx_, pixels_.data(), GL_UNSIGNED_BYTE, kW, kH)) return;
    const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    rendererName_ = renderer != nullptr ? renderer : "";
    ok_ = rendererName_.find("llvmpipe") != std::string::npos;
  }
  ~LlvmpipeContext() {
    if (ctx_ != nullptr) OSMesaDestroyContext(ctx_);
  }
  LlvmpipeContext(const LlvmpipeContext&) = delete;
  LlvmpipeContext& operator=(const LlvmpipeContext&) = delete;

  bool ok() const { return ok_; }
  const std::string& rendererName() const { return rendererName_; }

  // Draws triangles (NDC, 3 per triangle) in order; returns per pixel the
  // index of the triangle that wrote it (kNoPrimitive if none), rows in GL's
  // order: row 0 is the bottom row (OSMESA_Y_UP).
  std::vector<std::uint32_t> draw(const std::vector<glm::vec2>& ndc) {
    glViewport(0, 0, kW, kH);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_DITHER);
    glDisable(GL_BLEND);
    glShadeModel(GL_FLAT);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    glBegin(GL_TRIANGLES);
    for (std::size_t i = 0; i < ndc.size(); ++i) {
      const std::uint32_t code = std::uint32_t(i / 3) + 1;  // 24-bit colour code, exact through unorm8
      glColor4ub(GLubyte(code & 0xFF), GLubyte((code >> 8) & 0xFF), GLubyte((code >> 16) & 0xFF), 255);
      glVertex2f(ndc[i].x, ndc[i].y);
    }
    glEnd();
    glFinish();
    std::vector<std::uint32_t> ids(std::size_t(kW) * kH);
    for (std::size_t p = 0; p < ids.size(); ++p) {
      const std::uint32_t code = pixels_[4 * p] | (pixels_[4 * p + 1] << 8) | (pixels_[4 * p + 2] << 16);
      ids[p] = code == 0 ? raster::kNoPrimitive : code - 1;
    }
    return ids;
  }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> pixels_;
  bool ok_ = false;
  std::string rendererName_;
};

// Tessera's primitive IDs for the same triangles (rows top-down).
std::vector<std::uint32_t> tesseraIds(const std::vector<glm::vec2>& ndc) {
  std::vector<AttrVertex<1>> vertices;
  for (const glm::vec2& p : ndc) vertices.push_back({{p.x, p.y, 0.0f, 1.0f}, {0}});
  raster::Renderer renderer({.threads = 2, .tileSize = 32});
  raster::Framebuffer fb(kW, kH);
  drawList<1>(renderer, fb, coverageState(), vertices, IdColourFS<1>{});
  return fb.primitiveIds();
}

// Rows reversed: GL's bottom-up order <-> Tessera's top-down order.
std::vector<std::uint32_t> flipRows(const std::vector<std::uint32_t>& ids) {
  std::vector<std::uint32_t> out(ids.size());
  for (int y = 0; y < kH; ++y) {
    std::memcpy(&out[std::size_t(y) * kW], &ids[std::size_t(kH - 1 - y) * kW], kW * sizeof(std::uint32_t));
  }
  return out;
}

std::vector<glm::vec2> mirroredY(std::vector<glm::vec2> ndc) {
  for (glm::vec2& p : ndc) p.y = -p.y;
  return ndc;
}

glm::vec2 ndcOfFixed(const FixedPoint& p) {
  return glm::vec2(ndcFromWindow({double(p.x) / kRefSubpixelScale, double(p.y) / kRefSubpixelScale}, kW, kH));
}

// True if some pixel centre lies exactly on the segment ab; `horizontalOnly`
// restricts to segments with a.y == b.y.
bool centreOnSegment(const FixedPoint& a, const FixedPoint& b, int px, int py, bool horizontalOnly) {
  if (horizontalOnly && a.y != b.y) return false;
  const std::int64_t sx = std::int64_t(px) * kRefSubpixelScale + kRefSubpixelScale / 2;
  const std::int64_t sy = std::int64_t(py) * kRefSubpixelScale + kRefSubpixelScale / 2;
  const __int128 e = __int128(b.x - a.x) * (sy - a.y) - __int128(b.y - a.y) * (sx - a.x);
  return e == 0 && sx >= std::min(a.x, b.x) && sx <= std::max(a.x, b.x) && sy >= std::min(a.y, b.y) &&
         sy <= std::max(a.y, b.y);
}

bool anyCentreOnEdge(const FixedPoint (&t)[3]) {
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      for (int k = 0; k < 3; ++k)
        if (centreOnSegment(t[k], t[(k + 1) % 3], x, y, false)) return true;
  return false;
}

// One context per process, never destroyed (its memory stays reachable).
LlvmpipeContext& sharedLlvmpipe() {
  static LlvmpipeContext* const context = new LlvmpipeContext();
  return *context;
}

#if defined(__SANITIZE_THREAD__)
// llvmpipe's worker threads run uninstrumented Mesa code, whose own
// synchronization ThreadSanitizer cannot see: it would report Mesa's
// internals, and slowly. The comparison runs in the other builds.
#define TESSERA_LLVMPIPE_OR_SKIP(gl) \
  GTEST_SKIP() << "llvmpipe comparison is not run under ThreadSanitizer"; \
  LlvmpipeContext& gl = sharedLlvmpipe()
#else
// Declares `gl`, the shared context, or skips the test when none can be made.
#define TESSERA_LLVMPIPE_OR_SKIP(gl)                                                                  \
  LlvmpipeContext& gl = sharedLlvmpipe();                                                            \
  if (!(gl).ok()) {                                                                                   \
    GTEST_SKIP() << "OSMesa/llvmpipe context unavailable (renderer '" << (gl).rendererName() << "')"; \
  }
#endif

// Distance in 1/256 px from the centre of (px, py) to the line through ab.
double centreDistanceToLineFixed(const FixedPoint& a, const FixedPoint& b, int px, int py) {
  const double sx = double(px) * kRefSubpixelScale + kRefSubpixelScale / 2;
  const double sy = double(py) * kRefSubpixelScale + kRefSubpixelScale / 2;
  const double e = double(b.x - a.x) * (sy - double(a.y)) - double(b.y - a.y) * (sx - double(a.x));
  return std::abs(e) / std::hypot(double(b.x - a.x), double(b.y - a.y));
}

// Random on-screen triangles on the 1/256 grid with no pixel centre on any
// edge: coverage identical, triangle by triangle and for an overlapping set
// (the last triangle drawn owns each pixel in both).
TEST(LlvmpipeCoverage, IdenticalWhenNoCentreLiesOnAnEdge) {
  TESSERA_LLVMPIPE_OR_SKIP(gl);
  std::mt19937 rng(4242);
  std::uniform_int_distribution<std::int64_t> fx(0, kW * 256), fy(0, kH * 256);
  std::vector<glm::vec2> all;
  int tested = 0;
  while (tested < 300) {
    FixedPoint t[3];
    for (FixedPoint& p : t) p = {fx(rng), fy(rng)};
    if (doubleSignedAreaFixed(t[0], t[1], t[2]) == 0 || anyCentreOnEdge(t)) continue;
    const std::vector<glm::vec2> ndc = {ndcOfFixed(t[0]), ndcOfFixed(t[1]), ndcOfFixed(t[2])};
    EXPECT_EQ(countDifferences(maskOfAnyIds(tesseraIds(ndc)), maskOfAnyIds(flipRows(gl.draw(ndc)))), 0)
        << "triangle " << tested;
    if (all.size() < 3 * 40) all.insert(all.end(), ndc.begin(), ndc.end());
    ++tested;
  }
  EXPECT_EQ(tesseraIds(all), flipRows(gl.draw(all)));
}

// Triangles reaching off screen. llvmpipe clips them against the viewport's
// x/y planes in float (Gallium's draw module keeps clip_xy on; llvmpipe only
// enables its guard band on the "linear" fast path), so its cut points leave
// the 1/256 grid and are re-snapped: an edge may move by up to 1/512 px per
// axis, i.e. less than 1/256 px across. Tessera's 16384-px guard band keeps
// the original edges. So coverage may differ only at centres closer than
// 1/256 px to an edge; everywhere else it is identical.
TEST(LlvmpipeCoverage, OffScreenTrianglesDifferOnlyWithinASubpixelOfAnEdge) {
  TESSERA_LLVMPIPE_OR_SKIP(gl);
  std::mt19937 rng(99);
  int differing = 0, triangles = 0;
  for (int margin : {8, 200}) {
    std::uniform_int_distribution<std::int64_t> fx(-margin * 256, (kW + margin) * 256),
        fy(-margin * 256, (kH + margin) * 256);
    for (int trial = 0; trial < 500; ++trial) {
      FixedPoint t[3];
      for (FixedPoint& p : t) p = {fx(rng), fy(rng)};
      if (doubleSignedAreaFixed(t[0], t[1], t[2]) == 0 || anyCentreOnEdge(t)) continue;
      ++triangles;
      const std::vector<glm::vec2> ndc = {ndcOfFixed(t[0]), ndcOfFixed(t[1]), ndcOfFixed(t[2])};
      const std::vector<std::uint8_t> ours = maskOfAnyIds(tesseraIds(ndc));
      const std::vector<std::uint8_t> theirs = maskOfAnyIds(flipRows(gl.draw(ndc)));
      for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
          if (ours[std::size_t(y) * kW + std::size_t(x)] == theirs[std::size_t(y) * kW + std::size_t(x)]) continue;
          ++differing;
          double nearest = 1e30;
          for (int k = 0; k < 3; ++k) nearest = std::min(nearest, centreDistanceToLineFixed(t[k], t[(k + 1) % 3], x, y));
          EXPECT_LT(nearest, 1.0) << "margin " << margin << " trial " << trial << " pixel " << x << "," << y;
        }
      }
    }
  }
  // Informational bound: such near-edge differences are rare.
  EXPECT_LT(differing, triangles / 4) << differing << " differing pixels over " << triangles << " triangles";
}

// Vertices on pixel centres and half-pixel positions put many centres exactly
// on edges. llvmpipe's buffer (bottom-up rows) equals Tessera's rendering of
// the vertically mirrored triangles exactly, and Tessera's own image differs
// from llvmpipe's only at centres on horizontal edges.
TEST(LlvmpipeCoverage, EqualsTesseraMirroredAndDiffersOnlyOnHorizontalEdges) {
  TESSERA_LLVMPIPE_OR_SKIP(gl);
  std::mt19937 rng(777);
  int differing = 0;
  for (int trial = 0; trial < 300; ++trial) {
    FixedPoint t[3];
    for (FixedPoint& p : t) {
      if (trial % 2 == 0) {
        p = {std::int64_t(rng() % kW) * 256 + 128, std::int64_t(rng() % kH) * 256 + 128};  // pixel centres
      } else {
        p = {std::int64_t(rng() % (2 * kW)) * 128, std::int64_t(rng() % (2 * kH)) * 128};  // half-pixel grid
      }
    }
    if (doubleSignedAreaFixed(t[0], t[1], t[2]) == 0) continue;
    const std::vector<glm::vec2> ndc = {ndcOfFixed(t[0]), ndcOfFixed(t[1]), ndcOfFixed(t[2])};
    const std::vector<std::uint32_t> llvm = gl.draw(ndc);
    EXPECT_EQ(countDifferences(maskOfAnyIds(tesseraIds(mirroredY(ndc))), maskOfAnyIds(llvm)), 0) << "trial " << trial;
    const std::vector<std::uint8_t> ours = maskOfAnyIds(tesseraIds(ndc));
    const std::vector<std::uint8_t> theirs = maskOfAnyIds(flipRows(llvm));
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        const std::size_t i = std::size_t(y) * kW + std::size_t(x);
        if (ours[i] == theirs[i]) continue;
        ++differing;
        bool onHorizontal = false;
        for (int k = 0; k < 3; ++k) onHorizontal |= centreOnSegment(t[k], t[(k + 1) % 3], x, y, true);
        EXPECT_TRUE(onHorizontal) << "trial " << trial << " pixel " << x << "," << y
                                  << " differs but its centre is on no horizontal edge";
      }
    }
  }
  EXPECT_GT(differing, 0) << "the horizontal-edge convention difference should show on these sets";
}

// The shared-edge grid (7x5 quads, two triangles each): owner IDs per pixel.
std::vector<glm::vec2> gridNdc(bool jitter, std::mt19937& rng) {
  const int cols = 7, rows = 5;
  std::uniform_int_distribution<int> j(-60, 60);
  std::vector<FixedPoint> grid;
  for (int r = 0; r <= rows; ++r) {
    for (int c = 0; c <= cols; ++c) {
      // The outer ring lies exactly on the framebuffer border (inside the clip
      // volume, so llvmpipe does not clip; see the test above).
      FixedPoint p{c == 0 ? 0 : (c == cols ? kW * 256 : (c * kW / cols) * 256 + 128),
                   r == 0 ? 0 : (r == rows ? kH * 256 : (r * kH / rows) * 256 + 128)};
      if (jitter && c != 0 && c != cols) p.x += j(rng);
      if (jitter && r != 0 && r != rows) p.y += j(rng);
      grid.push_back(p);
    }
  }
  std::vector<glm::vec2> ndc;
  auto at = [&](int c, int r) { return ndcOfFixed(grid[std::size_t(r) * (cols + 1) + std::size_t(c)]); };
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const glm::vec2 p00 = at(c, r), p10 = at(c + 1, r), p01 = at(c, r + 1), p11 = at(c + 1, r + 1);
      for (const glm::vec2& p : (c + r) % 2 == 0 ? std::vector<glm::vec2>{p00, p10, p11, p00, p11, p01}
                                                 : std::vector<glm::vec2>{p10, p01, p00, p10, p11, p01}) {
        ndc.push_back(p);
      }
    }
  }
  return ndc;
}

TEST(LlvmpipeCoverage, SharedEdgeGridOwnersMatch) {
  TESSERA_LLVMPIPE_OR_SKIP(gl);
  std::mt19937 rng(5);
  // Jittered: no horizontal edge on screen, so the owners are identical.
  for (int i = 0; i < 3; ++i) {
    const std::vector<glm::vec2> ndc = gridNdc(true, rng);
    EXPECT_EQ(tesseraIds(ndc), flipRows(gl.draw(ndc))) << "jittered grid " << i;
  }
  // On pixel centres: horizontal shared edges run along rows of centres, which
  // llvmpipe gives to the triangle below in its y-up frame (above in ours);
  // mirrored, the owners are identical.
  const std::vector<glm::vec2> ndc = gridNdc(false, rng);
  const std::vector<std::uint32_t> llvm = gl.draw(ndc);
  EXPECT_EQ(tesseraIds(mirroredY(ndc)), llvm);
  EXPECT_NE(tesseraIds(ndc), flipRows(llvm));
  // Both are watertight: every pixel owned.
  for (std::uint32_t id : llvm) EXPECT_NE(id, raster::kNoPrimitive);
}

}  // namespace
}  // namespace tessera::testing

#endif  // TESSERA_HAVE_OSMESA
