// check_example_image.cpp — the independent check of the image that
// examples/normals.cpp writes (run by installed_package_test.cmake): every
// pixel against the exact unit sphere, ray cast in double per pixel centre.
// The scene constants below are the example's; the example is not linked here.
// Usage: tessera_example_image_check IMAGE.png; exit 0 when every checked
// pixel agrees, 1 otherwise (the first mismatches are printed).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>

#include "image/image_io.h"

namespace {

// examples/normals.cpp: 160 x 120, eye at (0, 0, 3) looking at the origin
// with y up (so eye space is world space shifted by 3 along z), fovy 45 deg,
// the unit sphere at the origin.
constexpr int kWidth = 160, kHeight = 120;
constexpr double kEyeZ = 3.0;
constexpr double kFovyDegrees = 45.0;

// Coverage is only checked away from the silhouette. The mesh is inscribed in
// the unit sphere (all its vertices lie on it), so a pixel-centre ray missing
// the sphere misses the mesh; one passing within the mesh's inner radius hits
// it. For 64 stacks x 128 slices every face spans at most pi/64 in u and v, so
// the inner radius is above cos(pi/64 * sqrt(2) / 2) = 0.9994. The margins of
// 1 % (~half a pixel at the rim) also absorb the rasterizer's 1/256-pixel snapping.
constexpr double kSurelyCovered = 0.99;  // ray's distance to the centre below this: covered
constexpr double kSurelyEmpty = 1.01;    // above this: background

// Colour: 0.5 n + 0.5 with n the exact sphere normal where the pixel-centre
// ray hits the sphere. The 8-bit file rounds (up to 0.5 level), and the
// normal interpolated over the tessellated sphere's faces (pi/64 wide, hit on
// the flat face rather than the sphere) is not quite the exact one: measured
// worst 0.81 levels in all over the checked pixels. 1.5 levels leaves room
// and still fails a wrong term (a normal off by 0.012, a swapped channel).
constexpr double kColourTolerance = 1.5 / 255.0;

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s IMAGE.png\n", argv[0]);
    return 2;
  }
  try {
    const tessera::image::Image image = tessera::image::readImage(argv[1]);
    if (image.width != kWidth || image.height != kHeight || image.channels != 4) {
      std::fprintf(stderr, "%s: %dx%d with %d channels, expected %dx%d RGBA\n", argv[1], image.width, image.height,
                   image.channels, kWidth, kHeight);
      return 1;
    }
    const double tanHalf = std::tan(kFovyDegrees / 2.0 * std::numbers::pi / 180.0);
    const double aspect = double(kWidth) / double(kHeight);
    int covered = 0, empty = 0, failures = 0;
    double worst = 0.0;
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        // Ray through the pixel centre, row 0 at the top; unit direction.
        double dx = (2.0 * (x + 0.5) / kWidth - 1.0) * tanHalf * aspect;
        double dy = (1.0 - 2.0 * (y + 0.5) / kHeight) * tanHalf;
        double dz = -1.0;
        const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
        dx /= len;
        dy /= len;
        dz /= len;
        // Origin o = (0, 0, kEyeZ): distance of the ray's line to the centre, |o x d|.
        const double along = -kEyeZ * dz;  // -(o . d), the closest approach
        const double distance = std::sqrt(std::max(0.0, kEyeZ * kEyeZ - along * along));
        double expected[4];
        if (distance > kSurelyEmpty) {
          expected[0] = expected[1] = expected[2] = expected[3] = 0.0;  // the example's clear colour
          ++empty;
        } else if (distance < kSurelyCovered) {
          const double t = along - std::sqrt(1.0 - distance * distance);  // the nearer hit
          const double n[3] = {t * dx, t * dy, kEyeZ + t * dz};           // unit: on the unit sphere
          for (int c = 0; c < 3; ++c) expected[c] = 0.5 * n[c] + 0.5;
          expected[3] = 1.0;
          ++covered;
        } else {
          continue;
        }
        for (int c = 0; c < 4; ++c) {
          const double error = std::abs(double(image.at(x, y, c)) - expected[c]);
          worst = std::max(worst, error);
          if (error > kColourTolerance && ++failures <= 10) {
            std::fprintf(stderr, "%s: pixel (%d, %d) channel %d is %.4f, expected %.4f\n", argv[1], x, y, c,
                         double(image.at(x, y, c)), expected[c]);
          }
        }
      }
    }
    std::printf("%s: %d covered and %d background pixels checked, worst error %.2f levels, %d failures\n", argv[1],
                covered, empty, worst * 255.0, failures);
    // The sphere's disc is ~8200 pixels: a check of fewer would be a check of nothing.
    if (covered < 7000 || empty < 10000) {
      std::fprintf(stderr, "%s: too few pixels checked\n", argv[1]);
      return 1;
    }
    return failures == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
