// The depth test: two overlapping rectangles at different depths in both
// submission orders, under every DepthFunc, with depth writes on and off and
// the test disabled, checked against a sequential model written here
// (OpenGL semantics: fragment passes when z_fragment <func> z_stored). The
// fragment shader counts its invocations, so "early Z" (no shading of a
// failing fragment) is checked too.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster/renderer.h"
#include "tests/support/raster_harness.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {
namespace {

using raster::DepthFunc;
using raster::Framebuffer;
using raster::Renderer;

// The model's own comparison (not raster::depthPasses).
bool modelPasses(DepthFunc f, double z, double stored) {
  switch (f) {
    case DepthFunc::Never: return false;
    case DepthFunc::Less: return z < stored;
    case DepthFunc::LEqual: return z <= stored;
    case DepthFunc::Equal: return z == stored;
    case DepthFunc::Greater: return z > stored;
    case DepthFunc::GEqual: return z >= stored;
    case DepthFunc::NotEqual: return z != stored;
    case DepthFunc::Always: return true;
  }
  return false;
}

const DepthFunc kAllFuncs[] = {DepthFunc::Never,   DepthFunc::Less,   DepthFunc::LEqual,   DepthFunc::Equal,
                               DepthFunc::Greater, DepthFunc::GEqual, DepthFunc::NotEqual, DepthFunc::Always};

// A pixel-aligned rectangle [x0, x1) x [y0, y1) at constant window depth:
// its edges lie on pixel boundaries, so it covers exactly those pixels.
struct Rect {
  int x0, y0, x1, y1;
  double zWindow;
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

constexpr int kW = 64, kH = 48;

void appendRect(const Rect& r, std::vector<AttrVertex<1>>& out) {
  const float z = float(r.zWindow * 2 - 1);  // exact for 0.25 and 0.75
  const glm::vec4 p00 = clipFromWindow({double(r.x0), double(r.y0)}, kW, kH, z);
  const glm::vec4 p10 = clipFromWindow({double(r.x1), double(r.y0)}, kW, kH, z);
  const glm::vec4 p01 = clipFromWindow({double(r.x0), double(r.y1)}, kW, kH, z);
  const glm::vec4 p11 = clipFromWindow({double(r.x1), double(r.y1)}, kW, kH, z);
  for (const glm::vec4& p : {p00, p10, p11, p00, p11, p01}) out.push_back({p, {0.5f}});
}

// Window depths are interpolated in float: 4 ulps of 0.75 cover the rounding
// of three weighted terms whose weights sum to 1 within a few ulps.
const double kDepthTolerance = std::ldexp(1.0, -22);

struct Scenario {
  std::vector<Rect> rects;  // in submission order; rect i owns primitives 2i, 2i+1
  raster::DepthState depth;
  float clearDepth;
};

void expectScenario(const Scenario& sc, const std::string& label) {
  std::vector<AttrVertex<1>> vertices;
  for (const Rect& r : sc.rects) appendRect(r, vertices);
  for (int threads : {1, 2}) {
    Renderer renderer({.threads = threads, .tileSize = 16});
    Framebuffer fb(kW, kH);
    fb.clear(glm::vec4(0), sc.clearDepth);
    PixelCounts counts(kW, kH);
    raster::RasterState state;
    state.cull = raster::CullMode::None;
    state.depth = sc.depth;
    drawList<1>(renderer, fb, state, vertices, counts.shader<1>());
    int bad = 0;
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        double stored = sc.clearDepth;
        bool written = false;
        int owner = -1, passes = 0;
        for (std::size_t i = 0; i < sc.rects.size(); ++i) {
          if (!sc.rects[i].contains(x, y)) continue;
          if (sc.depth.test && !modelPasses(sc.depth.func, sc.rects[i].zWindow, stored)) continue;
          owner = int(i);
          ++passes;
          if (sc.depth.test && sc.depth.write) {
            stored = sc.rects[i].zWindow;
            written = true;
          }
        }
        const std::uint32_t id = fb.primitiveId(x, y);
        const int gotOwner = id == raster::kNoPrimitive ? -1 : int(id / 2);
        const bool depthOk = written ? std::abs(fb.depth(x, y) - stored) <= kDepthTolerance
                                     : fb.depth(x, y) == sc.clearDepth;
        if ((gotOwner != owner || !depthOk || int(counts.at(x, y)) != passes) && bad++ < 3) {
          ADD_FAILURE() << label << " threads " << threads << " pixel " << x << "," << y << ": owner " << gotOwner
                        << " (expected " << owner << "), depth " << fb.depth(x, y) << " (expected " << stored
                        << "), shaded " << counts.at(x, y) << " times (expected " << passes << ")";
        }
      }
    }
    EXPECT_EQ(bad, 0) << label;
  }
}

const Rect kFar{4, 4, 40, 28, 0.75};
const Rect kNearRect{20, 12, 56, 40, 0.25};

TEST(DepthTest, EveryFuncBothOrdersAndClearValues) {
  for (DepthFunc f : kAllFuncs) {
    for (float clearDepth : {1.0f, 0.5f, 0.0f}) {
      for (bool farFirst : {true, false}) {
        for (bool write : {true, false}) {
          Scenario sc{farFirst ? std::vector<Rect>{kFar, kNearRect} : std::vector<Rect>{kNearRect, kFar},
                      {.test = true, .func = f, .write = write},
                      clearDepth};
          expectScenario(sc, "func " + std::to_string(int(f)) + " clear " + std::to_string(clearDepth) +
                                 (farFirst ? " far first" : " near first") + (write ? " write" : " no write"));
        }
      }
    }
  }
}

TEST(DepthTest, NearestWinsWithLessInEitherOrder) {
  // The default state (LESS, write on) keeps the nearer rectangle in the overlap.
  for (bool farFirst : {true, false}) {
    Scenario sc{farFirst ? std::vector<Rect>{kFar, kNearRect} : std::vector<Rect>{kNearRect, kFar}, {}, 1.0f};
    expectScenario(sc, farFirst ? "far first" : "near first");
  }
}

TEST(DepthTest, DisabledTestPassesEverythingAndWritesNothing) {
  for (bool farFirst : {true, false}) {
    Scenario sc{farFirst ? std::vector<Rect>{kFar, kNearRect} : std::vector<Rect>{kNearRect, kFar},
                {.test = false, .func = DepthFunc::Never, .write = true},
                0.5f};
    expectScenario(sc, farFirst ? "test off, far first" : "test off, near first");
  }
}

// The same geometry drawn twice produces bit-identical depths, so the
// equality-sensitive functions decide on exact ties.
TEST(DepthTest, IdenticalGeometryTiesFollowTheFunc) {
  // A slanted plane: depth varies across the rectangle, so ties are non-trivial values.
  std::vector<AttrVertex<1>> once;
  const glm::vec4 p00 = clipFromWindow({8.0, 6.0}, kW, kH, -0.3f), p10 = clipFromWindow({50.0, 6.0}, kW, kH, 0.6f);
  const glm::vec4 p01 = clipFromWindow({8.0, 40.0}, kW, kH, 0.1f), p11 = clipFromWindow({50.0, 40.0}, kW, kH, 0.2f);
  for (const glm::vec4& p : {p00, p10, p11, p00, p11, p01}) once.push_back({p, {0.5f}});
  struct Expect {
    DepthFunc f;
    bool secondWins;
  };
  const Expect cases[] = {{DepthFunc::Less, false},   {DepthFunc::LEqual, true},  {DepthFunc::Equal, true},
                          {DepthFunc::Greater, false}, {DepthFunc::GEqual, true}, {DepthFunc::NotEqual, false}};
  for (const Expect& e : cases) {
    Renderer renderer({.threads = 2, .tileSize = 16});
    Framebuffer fb(kW, kH);
    raster::RasterState state;
    state.cull = raster::CullMode::None;
    state.depth = {.test = true, .func = DepthFunc::Always, .write = true};
    drawList<1>(renderer, fb, state, once, IdColourFS<1>{}, 0);
    state.depth.func = e.f;
    drawList<1>(renderer, fb, state, once, IdColourFS<1>{}, 100);
    int first = 0, second = 0;
    for (std::uint32_t id : fb.primitiveIds()) {
      first += id < 2 ? 1 : 0;
      second += id >= 100 && id != raster::kNoPrimitive ? 1 : 0;
    }
    EXPECT_EQ(first + second, (50 - 8) * (40 - 6));
    EXPECT_EQ(e.secondWins ? first : second, 0) << "func " << int(e.f);
  }
}

}  // namespace
}  // namespace tessera::testing
