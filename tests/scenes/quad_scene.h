// quad_scene.h — the known scene of the render command's tests: two quads
// under an orthographic camera whose units are pixels, so every pixel's
// primitive ID is computed by hand (expectedId); and small file helpers.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "image/image_io.h"

#include "tests/support/contains.h"
#include "tests/support/temp_dir.h"

namespace tessera::scenes::quad_scene {

namespace fs = std::filesystem;
using tessera::testing::TempDir;

inline void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

inline std::string readFile(const fs::path& path) { return tessera::testing::readWholeFile(path); }

using tessera::testing::contains;

// Whether `file` holds exactly `text`; on a mismatch only the sizes are
// shown (the file may be a binary image).
inline ::testing::AssertionResult sameText(const fs::path& file, const std::string& text) {
  const std::string bytes = readFile(file);
  if (bytes == text) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << file << " holds " << bytes.size() << " bytes, not the " << text.size()
                                       << " of \"" << text << "\"";
}

// --- The known scene -------------------------------------------------------
// A 24x16 image, orthographic camera left=0 right=24 bottom=0 top=16, so one
// scene unit is one pixel, y up. Two objects, each a quad [x0,x1]x[y0,y1]
// made of triangles (x0,y0)(x1,y0)(x1,y1) and (x0,y0)(x1,y1)(x0,y1).
// Corners are integers, so pixel centres (at .5) never lie on a quad's
// border; and (x1-x0) - (y1-y0) is odd, so no centre lies on the diagonal
// either ((j+.5)(x1-x0) = (i+.5)(y1-y0) would need equal parity), hence no
// pixel depends on the fill rule's tie-breaking.
struct Quad {
  int x0, y0, x1, y1;
};
constexpr Quad kQuads[2] = {{2, 3, 7, 7}, {10, 5, 22, 14}};
constexpr int kWidth = 24, kHeight = 16;

inline std::string quadObj(const Quad& q) {
  std::ostringstream s;
  s << "v " << q.x0 << " " << q.y0 << " 0\n"
    << "v " << q.x1 << " " << q.y0 << " 0\n"
    << "v " << q.x1 << " " << q.y1 << " 0\n"
    << "v " << q.x0 << " " << q.y1 << " 0\n"
    << "f 1 2 3\nf 1 3 4\n";
  return s.str();
}

// Writes quads.json (plus its two OBJ files) into `dir`.
inline fs::path writeQuadScene(const TempDir& dir) {
  writeFile(dir / "a.obj", quadObj(kQuads[0]));
  writeFile(dir / "b.obj", quadObj(kQuads[1]));
  writeFile(dir / "quads.json", R"({
  "image": {"width": 24, "height": 16, "background": [0.25, 0.5, 1.0, 1.0]},
  "camera": {"type": "orthographic", "left": 0, "right": 24, "bottom": 0, "top": 16, "near": -1, "far": 1},
  "cull": "none",
  "objects": [{"mesh": "a.obj"}, {"mesh": "b.obj"}]
})");
  return dir / "quads.json";
}

// The primitive ID at pixel (px, row) of a width x height image whose
// columns span scene x in [xMin, xMax] and rows scene y in [0, 16], top row
// first. Object k's triangles are 2k (below the diagonal) and 2k+1.
inline std::uint32_t expectedId(int px, int row, int width, int height, double xMin, double xMax) {
  const double x = xMin + (px + 0.5) * (xMax - xMin) / width;
  const double y = (height - row - 0.5) * double(kHeight) / height;
  for (int k = 0; k < 2; ++k) {
    const Quad& q = kQuads[k];
    if (x < q.x0 || x > q.x1 || y < q.y0 || y > q.y1) continue;
    const bool belowDiagonal = (y - q.y0) * (q.x1 - q.x0) < (x - q.x0) * (q.y1 - q.y0);
    return std::uint32_t(2 * k + (belowDiagonal ? 0 : 1));
  }
  return 0xFFFFFFFFu;
}

inline void expectIds(const fs::path& file, int width, int height, double xMin, double xMax) {
  const image::PrimitiveIdImage ids = image::readPrimitiveIds(file);
  ASSERT_EQ(ids.width, width);
  ASSERT_EQ(ids.height, height);
  int covered = 0;
  for (int row = 0; row < height; ++row) {
    for (int px = 0; px < width; ++px) {
      const std::uint32_t want = expectedId(px, row, width, height, xMin, xMax);
      covered += want != 0xFFFFFFFFu;
      ASSERT_EQ(ids.at(px, row), want) << "pixel " << px << ", row " << row;
    }
  }
  EXPECT_GT(covered, 0);
}

}  // namespace tessera::scenes::quad_scene
