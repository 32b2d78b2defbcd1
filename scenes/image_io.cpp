#include "scenes/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <memory>
#include <system_error>

#include <OpenImageIO/imageio.h>

namespace tessera::scenes {
namespace {

namespace fs = std::filesystem;

// Under ThreadSanitizer, OpenImageIO's and OpenEXR's own worker pools live in
// uninstrumented Debian libraries, so TSan cannot see their hand-offs and
// reports races inside them. Image files are read and written on the calling
// thread there; elsewhere the libraries keep their defaults.
void configureImageLibrary() {
#if defined(__SANITIZE_THREAD__)
  static const bool configured = [] {
    OIIO::attribute("threads", 1);
    OIIO::attribute("exr_threads", -1);  // OpenImageIO: -1 = no OpenEXR worker threads
    return true;
  }();
  (void)configured;
#endif
}

std::string lowerExtension(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// IEC 61966-2-1, section 5.2 (linear -> non-linear), in double so that the
// 8-bit quantization below rounds the exact value, not a float approximation.
double srgbEncodeExact(double c) {
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

// Clamps to [0, 1]; NaN goes to 0 (the comparisons are false for NaN), so no
// input can produce an out-of-range byte.
double clamp01(double c) { return c > 0.0 ? (c < 1.0 ? c : 1.0) : 0.0; }

std::uint8_t quantize8(float c, bool srgb) {
  double v = clamp01(c);
  if (srgb) v = clamp01(srgbEncodeExact(v));
  return std::uint8_t(std::lround(v * 255.0));
}

// A name beside `file` that no other writer uses: same directory (so the
// rename is atomic and never crosses file systems), hidden, and ending in the
// same extension (OpenImageIO picks its writer by extension).
fs::path temporaryPathFor(const fs::path& file) {
  static std::atomic<unsigned> counter{0};
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + string.
  std::string name(".");
  name += file.stem().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  name += '-';
  name += std::to_string(counter.fetch_add(1));
  name += file.extension().string();
  return file.parent_path() / name;
}

// Checks what can be checked before any file is created.
void checkDestination(const fs::path& file) {
  std::error_code ec;
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  if (!fs::is_directory(dir, ec)) throw ImageError(file, "directory " + dir.string() + " does not exist");
  if (fs::is_directory(file, ec)) throw ImageError(file, "is a directory");
}

// Writes `pixels` (of `type`, spec's layout) to a temporary file and renames
// it over `file`. On any failure the temporary file is removed.
void writeAtomically(const fs::path& file, const OIIO::ImageSpec& spec, OIIO::TypeDesc type, const void* pixels) {
  checkDestination(file);
  const fs::path tmp = temporaryPathFor(file);
  auto fail = [&](const std::string& message) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw ImageError(file, message);
  };
  {
    configureImageLibrary();
    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(tmp.string());
    if (!out) fail("no OpenImageIO writer for this extension: " + OIIO::geterror());
    if (!out->open(tmp.string(), spec)) fail("cannot open for writing: " + out->geterror());
    if (!out->write_image(type, pixels)) {
      const std::string error = out->geterror();
      out->close();
      fail("write failed: " + error);
    }
    if (!out->close()) fail("write failed on close: " + out->geterror());
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) fail("cannot rename " + tmp.string() + " into place: " + ec.message());
}

std::unique_ptr<OIIO::ImageInput> openForReading(const fs::path& file) {
  // Without this hint OpenImageIO premultiplies colour by alpha when it reads
  // a PNG (or a TIFF with unassociated alpha); tests want the stored values.
  configureImageLibrary();
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(file.string(), &config);
  if (!in) throw ImageError(file, "cannot read image: " + OIIO::geterror());
  return in;
}

}  // namespace

ImageFormat imageFormatFor(const fs::path& file) {
  const std::string ext = lowerExtension(file);
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".exr") return ImageFormat::Exr;
  if (ext == ".tif" || ext == ".tiff") return ImageFormat::Tiff;
  throw ImageError(file, "unsupported image extension '" + file.extension().string() +
                             "' (use .png, .exr, .tif or .tiff)");
}

bool isEightBit(ImageFormat format) { return format == ImageFormat::Png; }

float srgbEncode(float c) { return float(srgbEncodeExact(c)); }

void writeImage(const raster::Framebuffer& fb, const fs::path& file, ColorEncoding encoding) {
  const ImageFormat format = imageFormatFor(file);
  const int w = fb.width(), h = fb.height();
  const std::vector<glm::vec4>& colors = fb.colors();
  if (isEightBit(format)) {
    const bool srgb = encoding == ColorEncoding::Srgb;
    std::vector<std::uint8_t> bytes(colors.size() * 4);
    for (std::size_t i = 0; i < colors.size(); ++i) {
      bytes[4 * i + 0] = quantize8(colors[i].r, srgb);
      bytes[4 * i + 1] = quantize8(colors[i].g, srgb);
      bytes[4 * i + 2] = quantize8(colors[i].b, srgb);
      bytes[4 * i + 3] = quantize8(colors[i].a, false);  // alpha is coverage-like, never encoded
    }
    OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::UINT8);
    // Store colour as given: OpenImageIO would otherwise divide it by alpha,
    // assuming our buffer is premultiplied (it is not: nothing blends).
    spec.attribute("oiio:UnassociatedAlpha", 1);
    spec.attribute("oiio:ColorSpace", srgb ? "sRGB" : "Linear");
    writeAtomically(file, spec, OIIO::TypeDesc::UINT8, bytes.data());
    return;
  }
  // Float formats: the framebuffer's values, bit for bit (glm::vec4 is four
  // contiguous floats, so the colour vector is already interleaved RGBA).
  static_assert(sizeof(glm::vec4) == 4 * sizeof(float));
  OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::FLOAT);
  spec.attribute("oiio:ColorSpace", "Linear");
  if (format == ImageFormat::Exr) spec.attribute("compression", "zip");
  writeAtomically(file, spec, OIIO::TypeDesc::FLOAT, colors.data());
}

void writePrimitiveIds(const raster::Framebuffer& fb, const fs::path& file) {
  const std::string ext = lowerExtension(file);
  if (ext != ".tif" && ext != ".tiff" && ext != ".exr") {
    throw ImageError(file, "unsupported primitive-ID extension '" + file.extension().string() +
                               "' (use .tif, .tiff or .exr: they store 32-bit unsigned integers)");
  }
  OIIO::ImageSpec spec(fb.width(), fb.height(), 1, OIIO::TypeDesc::UINT32);
  spec.channelnames = {"id"};
  if (ext == ".exr") spec.attribute("compression", "zip");
  writeAtomically(file, spec, OIIO::TypeDesc::UINT32, fb.primitiveIds().data());
}

Image readImage(const fs::path& file) {
  std::unique_ptr<OIIO::ImageInput> in = openForReading(file);
  const OIIO::ImageSpec& spec = in->spec();
  Image image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.pixels.resize(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data())) {
    throw ImageError(file, "cannot read pixels: " + in->geterror());
  }
  in->close();
  return image;
}

PrimitiveIdImage readPrimitiveIds(const fs::path& file) {
  std::unique_ptr<OIIO::ImageInput> in = openForReading(file);
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.nchannels != 1 || spec.format != OIIO::TypeDesc::UINT32) {
    throw ImageError(file, "not a primitive-ID image (want one uint32 channel, found " +
                               std::to_string(spec.nchannels) + " channel(s) of " + spec.format.c_str() + ")");
  }
  PrimitiveIdImage image;
  image.width = spec.width;
  image.height = spec.height;
  image.ids.resize(std::size_t(spec.width) * std::size_t(spec.height));
  if (!in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT32, image.ids.data())) {
    throw ImageError(file, "cannot read pixels: " + in->geterror());
  }
  in->close();
  return image;
}

}  // namespace tessera::scenes
