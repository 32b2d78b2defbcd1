// The ground truth does not depend on the camera's depth convention
// (raster/depth_convention.h): its rays run from the near plane's z_ndc to
// the far plane's, whichever values the convention gives them, so the same
// scene in the four conventions gives the same pixels (up to the float
// rounding of the different projection matrices, inverted in double), and
// the truth refuses the depth tests that do not keep the nearest surface.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "raster/framebuffer.h"
#include "reference/truth_renderer.h"
#include "scenes/scene_file.h"

namespace tessera::reference {
namespace {

std::string sceneText(const std::string& camera, const std::string& depth = "") {
  return R"({"image": {"width": 96, "height": 72}, "camera": {"type": "perspective", "eye": [0, 0, 4], )"
         R"("target": [0, 0, 0], "near": 0.5, "far": 20)" +
         camera + "}" + depth +
         R"(, "lights": [{"position": [1, 2, 3, 1], "specular": [1, 1, 1]}],
            "materials": {"m": {"diffuse": [0.8, 0.5, 0.2], "specular": [1, 1, 1], "shininess": 40}},
            "objects": [{"mesh": {"sphere": {"radius": 1}}, "material": "m"},
                        {"mesh": {"plane": {"size": 6}}, "material": "m",
                         "transform": {"translate": [0, 0, -1.5]}}]})";
}

TEST(TruthDepthConvention, EveryConventionGivesTheSamePixels) {
  raster::Framebuffer reference(96, 72);
  TruthRenderer(scenes::parseScene(sceneText(""), "standard.json")).render(reference, 2);
  int covered = 0;
  for (int y = 0; y < 72; ++y) {
    for (int x = 0; x < 96; ++x) covered += truthCovers(reference, x, y) ? 1 : 0;
  }
  EXPECT_GT(covered, 96 * 72 / 2);  // the sphere and the plane behind it: both objects are traced
  for (const char* convention : {R"(, "clip_depth": "zero_to_one")", R"(, "reversed_z": true)",
                                 R"(, "clip_depth": "zero_to_one", "reversed_z": true)"}) {
    raster::Framebuffer fb(96, 72);
    TruthRenderer(scenes::parseScene(sceneText(convention), "convention.json")).render(fb, 2);
    double worst = 0;
    int coverageDiffers = 0;
    for (int y = 0; y < 72; ++y) {
      for (int x = 0; x < 96; ++x) {
        coverageDiffers += truthCovers(fb, x, y) != truthCovers(reference, x, y) ? 1 : 0;
        for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::abs(fb.color(x, y)[c] - reference.color(x, y)[c])));
      }
    }
    EXPECT_EQ(coverageDiffers, 0) << convention;
    // The rays differ by the rounding of the projections' float entries
    // (~1e-7 relative in the ray's ends): colour differences of that order,
    // far below one 8-bit level, on the sphere's silhouette a little more.
    EXPECT_LT(worst, 1e-4) << convention;
  }
}

TEST(TruthDepthConvention, ReversedNeedsGreaterOrGequal) {
  EXPECT_NO_THROW(TruthRenderer(scenes::parseScene(sceneText(R"(, "reversed_z": true)", R"(, "depth": {"func": "gequal"})"),
                                                   "gequal.json")));
  try {
    TruthRenderer(scenes::parseScene(sceneText(R"(, "reversed_z": true)", R"(, "depth": {"func": "less"})"), "less.json"));
    ADD_FAILURE() << "reversed depth with func less accepted";
  } catch (const scenes::InputError& e) {
    EXPECT_EQ(e.field, "depth");
    EXPECT_NE(std::string(e.what()).find("greater"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tessera::reference
