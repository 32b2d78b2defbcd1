// Image output round trips through OpenImageIO, checked against encodings
// computed independently here (byte quantization, the IEC 61966-2-1 sRGB
// curve in double precision), plus the no-half-written-file guarantees.
#include "image/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenes/render.h"
#include "scenes/scene_file.h"
#include "tests/support/temp_dir.h"

namespace tessera::scenes {
namespace {

using namespace image;

namespace fs = std::filesystem;

using tessera::testing::TempDir;

// Oracle: the 8-bit value of a linear channel, round(clamp(c, 0, 1) * 255).
int expectedLinearByte(double c) {
  const double clamped = std::min(1.0, std::max(0.0, c));
  return int(std::floor(clamped * 255.0 + 0.5));
}

// Oracle: IEC 61966-2-1 encoding written out here from the standard's
// formula (threshold 0.0031308, slope 12.92, exponent 1/2.4, offset 0.055).
int expectedSrgbByte(double c) {
  const double l = std::min(1.0, std::max(0.0, c));
  const double v = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
  return int(std::floor(v * 255.0 + 0.5));
}

// A framebuffer whose pixels sweep [-0.25, 1.25] in each channel with
// distinct values per channel, alpha included (not 1, to catch any
// premultiplication on the way).
raster::Framebuffer sweepFramebuffer(int w, int h) {
  raster::Framebuffer fb(w, h);
  const int n = w * h;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int i = y * w + x;
      const float t = float(i) / float(n - 1);
      fb.color(x, y) = glm::vec4(-0.25f + 1.5f * t, 1.25f - 1.5f * t, t * t, 0.1f + 0.8f * t);
    }
  }
  return fb;
}

int decodedByte(const Image& image, int x, int y, int c) {
  // 8-bit files decode to byte / 255; the byte is recovered exactly by rounding.
  return int(std::lround(image.at(x, y, c) * 255.0f));
}

TEST(ImageIo, PngLinearIsRoundedClampedBytes) {
  TempDir dir("image_io_png_linear");
  const raster::Framebuffer fb = sweepFramebuffer(64, 16);
  const fs::path file = dir.path() / "out.png";
  writeImage(fb, file, ColorEncoding::Linear);
  const Image image = readImage(file);
  ASSERT_EQ(image.width, 64);
  ASSERT_EQ(image.height, 16);
  ASSERT_EQ(image.channels, 4);
  for (int y = 0; y < fb.height(); ++y) {
    for (int x = 0; x < fb.width(); ++x) {
      const glm::vec4 c = fb.color(x, y);
      for (int k = 0; k < 4; ++k) {
        ASSERT_EQ(decodedByte(image, x, y, k), expectedLinearByte(c[k])) << "pixel " << x << "," << y << " ch " << k;
      }
    }
  }
}

// The 8-bit quantization against std::lround of the exact product (a float
// times 255 is exact in double) around every rounding boundary: for each
// byte n the 33 floats nearest (n + 1/2) / 255 (no float is exactly on it:
// 510 is not a power of two), plus the ends, out-of-range and non-finite
// values (NaN is stored as 0, as clamp(c, 0, 1) with NaN comparing false).
TEST(ImageIo, PngLinearBytesMatchLroundAtEveryRoundingBoundary) {
  std::vector<float> values = {0.0f, -0.0f, std::numeric_limits<float>::denorm_min(), 1.0f,
                               std::nextafter(1.0f, 0.0f), 1.5f, -1.0f, std::numeric_limits<float>::infinity(),
                               -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()};
  for (int n = 0; n < 255; ++n) {
    float f = float((n + 0.5) / 255.0);
    for (int k = 0; k < 16; ++k) f = std::nextafter(f, 0.0f);
    for (int k = 0; k < 33; ++k, f = std::nextafter(f, 2.0f)) values.push_back(f);
  }
  const int w = 64, h = int((values.size() + 4 * w - 1) / (4 * w));
  values.resize(std::size_t(4 * w * h), 0.5f);
  raster::Framebuffer fb(w, h);
  for (int i = 0; i < w * h; ++i) {
    fb.color(i % w, i / w) = glm::vec4(values[4 * i], values[4 * i + 1], values[4 * i + 2], values[4 * i + 3]);
  }
  TempDir dir("image_io_png_boundaries");
  const fs::path file = dir.path() / "out.png";
  writeImage(fb, file, ColorEncoding::Linear);
  const Image image = readImage(file);
  ASSERT_EQ(image.width, w);
  ASSERT_EQ(image.height, h);
  for (int i = 0; i < w * h; ++i) {
    for (int c = 0; c < 4; ++c) {
      const float v = values[std::size_t(4 * i + c)];
      const double clamped = std::isnan(v) ? 0.0 : std::min(1.0, std::max(0.0, double(v)));
      ASSERT_EQ(decodedByte(image, i % w, i / w, c), std::lround(clamped * 255.0))
          << "value " << std::hexfloat << v << " (pixel " << i << ", channel " << c << ")";
    }
  }
}

std::vector<char> fileBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The RGBA8 colour plane (what `tessera render -o x.png` draws into) gives
// the PNG file of the float plane, byte for byte, on every shading path;
// outputs that need floats or sRGB refuse such a framebuffer.
TEST(ImageIo, PngFromTheRgba8PlaneEqualsPngFromTheFloatPlane) {
  Scene scene = loadSceneFile(fs::path(TESSERA_SOURCE_DIR) / "scenes" / "multi-object.json");
  setImageSize(scene, 157, 93);
  TempDir dir("image_io_rgba8_plane");
  for (shading::ShadingPath path : {shading::ShadingPath::FlatConstant, shading::ShadingPath::Flat,
                                    shading::ShadingPath::Gouraud, shading::ShadingPath::Phong}) {
    for (SceneObject& object : scene.objects) object.surface.path = path;
    raster::Renderer renderer(raster::RenderOptions{.threads = 2, .tileSize = 16});
    raster::Framebuffer floats(157, 93, raster::PrimitiveIdPlane::No);
    raster::Framebuffer bytes(157, 93, raster::PrimitiveIdPlane::No, raster::ColorPlane::Unorm8);
    renderScene(scene, renderer, floats);
    renderScene(scene, renderer, bytes);
    writeImage(floats, dir.path() / "floats.png", ColorEncoding::Linear);
    writeImage(bytes, dir.path() / "bytes.png", ColorEncoding::Linear);
    const std::vector<char> expected = fileBytes(dir.path() / "floats.png");
    EXPECT_GT(expected.size(), 1000u);
    EXPECT_EQ(fileBytes(dir.path() / "bytes.png"), expected) << int(path);
  }
  raster::Framebuffer bytes(8, 8, raster::PrimitiveIdPlane::Yes, raster::ColorPlane::Unorm8);
  EXPECT_THROW(writeImage(bytes, dir.path() / "x.exr"), std::logic_error);
  EXPECT_THROW(writeImage(bytes, dir.path() / "x.png", ColorEncoding::Srgb), std::logic_error);
  EXPECT_FALSE(fs::exists(dir.path() / "x.exr"));
  EXPECT_FALSE(fs::exists(dir.path() / "x.png"));
}

TEST(ImageIo, PngSrgbFollowsIec61966TransferFunction) {
  TempDir dir("image_io_png_srgb");
  const raster::Framebuffer fb = sweepFramebuffer(64, 16);
  const fs::path file = dir.path() / "out.png";
  writeImage(fb, file, ColorEncoding::Srgb);
  const Image image = readImage(file);
  ASSERT_EQ(image.channels, 4);
  for (int y = 0; y < fb.height(); ++y) {
    for (int x = 0; x < fb.width(); ++x) {
      const glm::vec4 c = fb.color(x, y);
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(decodedByte(image, x, y, k), expectedSrgbByte(c[k])) << "pixel " << x << "," << y << " ch " << k;
      }
      // Alpha is never sRGB-encoded.
      ASSERT_EQ(decodedByte(image, x, y, 3), expectedLinearByte(c[3]));
    }
  }
}

TEST(ImageIo, SrgbCurveKnownPoints) {
  // Values from the standard's formula, evaluated by hand: the linear
  // segment's end (0.0031308 -> 0.04045), mid-grey 0.5 -> 0.735357, and the
  // ends. Tolerance 1e-6: float evaluation of a value of order 1.
  EXPECT_NEAR(srgbEncode(0.0f), 0.0, 1e-7);
  EXPECT_NEAR(srgbEncode(0.0031308f), 0.04044994, 1e-6);
  EXPECT_NEAR(srgbEncode(0.5f), 0.7353569, 1e-6);
  EXPECT_NEAR(srgbEncode(1.0f), 1.0, 1e-6);
}

// Float formats keep the framebuffer's values bit for bit (32-bit float
// samples, so no half rounding), including out-of-range values.
void expectFloatRoundTripExact(const std::string& name) {
  TempDir dir("image_io_float_" + name.substr(1));
  raster::Framebuffer fb(37, 11);
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> dist(-2.0f, 3.0f);
  for (int y = 0; y < fb.height(); ++y)
    for (int x = 0; x < fb.width(); ++x) fb.color(x, y) = glm::vec4(dist(rng), dist(rng), dist(rng), dist(rng));
  const fs::path file = dir.path() / ("out" + name);
  writeImage(fb, file, ColorEncoding::Srgb);  // encoding is ignored for float formats
  const Image image = readImage(file);
  ASSERT_EQ(image.width, 37);
  ASSERT_EQ(image.height, 11);
  ASSERT_EQ(image.channels, 4);
  for (int y = 0; y < fb.height(); ++y)
    for (int x = 0; x < fb.width(); ++x)
      for (int k = 0; k < 4; ++k) ASSERT_EQ(image.at(x, y, k), fb.color(x, y)[k]) << name << " " << x << "," << y;
}

TEST(ImageIo, ExrFloatRoundTripIsExact) { expectFloatRoundTripExact(".exr"); }
TEST(ImageIo, TiffFloatRoundTripIsExact) { expectFloatRoundTripExact(".tif"); }
TEST(ImageIo, ExtensionIsCaseInsensitive) { expectFloatRoundTripExact(".TIFF"); }

// IDs that a float path would corrupt (above 2^24) and the "none" value.
void expectPrimitiveIdsRoundTripExact(const std::string& ext) {
  TempDir dir("image_io_ids_" + ext.substr(1));
  raster::Framebuffer fb(19, 7);  // cleared: every ID is kNoPrimitive
  const std::uint32_t special[] = {0u, 1u, (1u << 24) + 1u, 0x7FFFFFFFu, 0xFFFFFFFEu};
  for (int i = 0; i < 5; ++i) fb.primitiveId(i, 0) = special[i];
  for (int y = 1; y < fb.height(); y += 2)
    for (int x = 0; x < fb.width(); ++x) fb.primitiveId(x, y) = std::uint32_t(y * 1000003 + x * 7919);
  const fs::path file = dir.path() / ("ids" + ext);
  writePrimitiveIds(fb, file);
  const PrimitiveIdImage ids = readPrimitiveIds(file);
  ASSERT_EQ(ids.width, 19);
  ASSERT_EQ(ids.height, 7);
  for (int y = 0; y < fb.height(); ++y)
    for (int x = 0; x < fb.width(); ++x) ASSERT_EQ(ids.at(x, y), fb.primitiveId(x, y)) << ext << " " << x << "," << y;
  EXPECT_EQ(ids.at(fb.width() - 1, 0), 0xFFFFFFFFu);
  EXPECT_EQ(dir.entryCount(), 1u) << "temporary file left behind";
}

TEST(ImageIo, PrimitiveIdsTiffRoundTripIsExact) { expectPrimitiveIdsRoundTripExact(".tif"); }
TEST(ImageIo, PrimitiveIdsExrRoundTripIsExact) { expectPrimitiveIdsRoundTripExact(".exr"); }

TEST(ImageIo, MissingDirectoryThrowsNamingFileAndLeavesNothing) {
  TempDir dir("image_io_missing_dir");
  const raster::Framebuffer fb(8, 8);
  const fs::path missing = dir.path() / "no_such_dir";
  for (const char* name : {"out.png", "out.exr", "out.tif"}) {
    const fs::path file = missing / name;
    try {
      writeImage(fb, file);
      FAIL() << "no exception for " << file;
    } catch (const ImageError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
    EXPECT_THROW(writePrimitiveIds(fb, missing / "ids.tif"), ImageError);
  }
  EXPECT_FALSE(fs::exists(missing));
  EXPECT_EQ(dir.entryCount(), 0u);
}

TEST(ImageIo, UnknownExtensionThrowsAndLeavesNothing) {
  TempDir dir("image_io_unknown_ext");
  const raster::Framebuffer fb(8, 8);
  for (const char* name : {"out.jpg", "out", "out.png.bak"}) {
    const fs::path file = dir.path() / name;
    try {
      writeImage(fb, file);
      FAIL() << "no exception for " << file;
    } catch (const ImageError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
  }
  // PNG cannot hold 32-bit IDs.
  EXPECT_THROW(writePrimitiveIds(fb, dir.path() / "ids.png"), ImageError);
  EXPECT_EQ(dir.entryCount(), 0u);
}

TEST(ImageIo, RewriteReplacesFileAndLeavesNoTemporary) {
  TempDir dir("image_io_rewrite");
  raster::Framebuffer fb(4, 4);
  const fs::path file = dir.path() / "out.png";
  fb.clear(glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
  writeImage(fb, file);
  fb.clear(glm::vec4(0.0f, 1.0f, 0.0f, 1.0f));
  writeImage(fb, file);
  const Image image = readImage(file);
  EXPECT_EQ(decodedByte(image, 2, 2, 0), 0);
  EXPECT_EQ(decodedByte(image, 2, 2, 1), 255);
  EXPECT_EQ(dir.entryCount(), 1u);
}

TEST(ImageIo, DestinationIsDirectoryThrows) {
  TempDir dir("image_io_dest_dir");
  fs::create_directory(dir.path() / "x.png");
  EXPECT_THROW(writeImage(raster::Framebuffer(4, 4), dir.path() / "x.png"), ImageError);
  EXPECT_EQ(dir.entryCount(), 1u);
}

TEST(ImageIo, ReadingMissingOrWrongFileThrowsNamingFile) {
  TempDir dir("image_io_read_errors");
  const fs::path missing = dir.path() / "absent.png";
  try {
    readImage(missing);
    FAIL();
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  // A colour image is not a primitive-ID image.
  const fs::path colour = dir.path() / "colour.tif";
  writeImage(raster::Framebuffer(4, 4), colour);
  EXPECT_THROW(readPrimitiveIds(colour), ImageError);
}

}  // namespace
}  // namespace tessera::scenes
