#include "scenes/image_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <system_error>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

namespace tessera::scenes {
namespace {

namespace fs = std::filesystem;

// Under ThreadSanitizer, OpenImageIO's and OpenEXR's own worker pools live in
// uninstrumented Debian libraries, so TSan cannot see their hand-offs and
// reports races inside them. Image files are read and written on the calling
// thread there; elsewhere the libraries keep their defaults.
// libpng's PNG_FILTER_UP (png.h): each row stored as its difference from
// the row above. Rendered frames are smooth vertically; one fixed filter
// spares libpng the per-row trial of all five.
constexpr int kPngFilterUp = 0x20;

// The zlib strategy for a PNG level. OpenImageIO 2.4's PNG writer takes the
// level from "png:compressionLevel" and the strategy from "compression"
// ("rle" = Z_RLE, anything else Z_DEFAULT_STRATEGY; pngoutput.cpp, open()).
// Level 1 uses Z_RLE: matches only at distance 1 (a run of equal bytes),
// which after the "up" filter is what a rendered frame's flat and smooth
// regions are; measured on 1080p frames it is as fast as or faster than
// level 1's LZ77 and its files as small or up to 25 % smaller (README,
// Performance). zlib ignores the level under Z_RLE, so 2..9 keep LZ77.
const char* pngStrategy(int level) { return level == 1 ? "rle" : "default"; }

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

// round(clamp(c, 0, 1) * 255) with ties away from zero, std::lround's
// rounding, without its libm call (lround was a third of a 1080p PNG's
// time). Exact: v = clamp01(c) is a float, m 2^-k with m < 2^24, so
// x = 255 v has at most 32 significant bits and is exact in double. The sum
// x + 0.5 < 256.5 is rounded by at most 2^-45, so truncating it can differ
// from floor(x + 1/2) only if x lies within 2^-45 of some n - 1/2 without
// equalling it; but x - (n - 1/2) = (510 m - (2n - 1) 2^k) 2^-(k+1), and
// x >= 1/2 needs v >= 2^-9, so k <= 33 and a non-zero difference is at
// least 2^-34. An exact tie gives x + 0.5 = n exactly: n, as lround.
std::uint8_t quantizeLinear8(float c) { return std::uint8_t(int(clamp01(c) * 255.0 + 0.5)); }

// sRGB: the encoded value is a general double, so lround rounds it.
std::uint8_t quantizeSrgb8(float c) { return std::uint8_t(std::lround(clamp01(srgbEncodeExact(clamp01(c))) * 255.0)); }

// `pixels` colours as 8-bit RGBA into `bytes` (4 per pixel): colour linear
// or sRGB-encoded, alpha always linear (coverage-like, never encoded).
void quantizeRgba8(const glm::vec4* colors, std::size_t pixels, bool srgb, std::uint8_t* bytes) {
  static_assert(sizeof(glm::vec4) == 4 * sizeof(float));
  const float* in = reinterpret_cast<const float*>(colors);  // interleaved RGBA
  const std::size_t n = 4 * pixels;
  if (!srgb) {
    for (std::size_t i = 0; i < n; ++i) bytes[i] = quantizeLinear8(in[i]);
    return;
  }
  for (std::size_t i = 0; i < n; i += 4) {
    bytes[i + 0] = quantizeSrgb8(in[i + 0]);
    bytes[i + 1] = quantizeSrgb8(in[i + 1]);
    bytes[i + 2] = quantizeSrgb8(in[i + 2]);
    bytes[i + 3] = quantizeLinear8(in[i + 3]);
  }
}

// PNG rows quantized per band of this many, each band encoded while it is
// still in cache (16 rows of 1920 pixels: 120 KiB), instead of a whole 8-bit
// copy of the image (8 MiB at 1080p, page-faulted in for one pass).
constexpr int kPngBandRows = 16;

// Writes the pixels through an opened ImageOutput; false on failure.
using PixelWriter = std::function<bool(OIIO::ImageOutput&)>;

// The whole buffer `pixels` of `type` in one call.
PixelWriter wholeImage(OIIO::TypeDesc type, const void* pixels) {
  return [type, pixels](OIIO::ImageOutput& writer) { return writer.write_image(type, pixels); };
}

// Encodes the pixels that `writePixels` passes (in spec's layout) with the
// writer for the destination's extension into `out`'s temporary file.
//
// PNG is encoded into memory and the bytes written by StagedFile::write,
// which checks every write(), fsync() and close(). OpenImageIO 2.4.7's PNG
// writer does not: under a file-size limit strace shows its write() calls
// failing with EFBIG while open(), write_image() and close() all return true,
// so a full disk left a truncated PNG behind an exit status of 0. (An 8-bit
// image is at most 1 GiB here, so the copy in memory is affordable.)
// The EXR and TIFF writers report such failures themselves; they write the
// temporary directly (a float image can be 4 GiB, too large to double), and
// StagedFile::sync then fsyncs it so that a write-back error counts too.
void encodeInto(StagedFile& out, OIIO::ImageSpec spec, const PixelWriter& writePixels) {
  // Reproducible bytes: an empty DateTime keeps OpenImageIO's TIFF and EXR
  // writers from stamping the current time (TIFF DateTime, EXR capDate).
  spec.attribute("DateTime", "");
  const std::string destination = out.destination().string();
  auto fail = [&](const std::string& message) { throw ImageError(out.destination(), message); };
  configureImageLibrary();
  std::unique_ptr<OIIO::ImageOutput> writer = OIIO::ImageOutput::create(destination);
  if (!writer) fail("no OpenImageIO writer for this extension: " + OIIO::geterror());
  const bool inMemory = imageFormatFor(out.destination()) == ImageFormat::Png;
  std::vector<unsigned char> encoded;
  // Room for the worst case (stored: the rows, a filter byte per row, zlib's
  // 5 bytes per stored block of at most 64 KiB, the chunks), so the vector
  // never grows: growing it copied the file and faulted in fresh pages each
  // time (a stored 1080p PNG took 56-100 ms of CPU, 11-16 ms reserved, on the
  // loaded machine). Pages never written are never touched: this costs
  // address space, not memory.
  if (inMemory) {
    encoded.reserve(spec.image_bytes() + std::size_t(spec.height) + spec.image_bytes() / 8192 + 65536);
  }
  OIIO::Filesystem::IOVecOutput memory(encoded);
  if (inMemory && !(writer->supports("ioproxy") && writer->set_ioproxy(&memory))) {
    fail("OpenImageIO's PNG writer cannot write to memory");
  }
  const std::string target = inMemory ? destination : out.temporary().string();
  if (!writer->open(target, spec)) fail("cannot open for writing: " + writer->geterror());
  if (!writePixels(*writer)) {
    const std::string error = writer->geterror();
    writer->close();
    fail("write failed: " + error);
  }
  if (!writer->close()) fail("write failed on close: " + writer->geterror());
  writer.reset();
  if (inMemory) {
    out.write(encoded);
  } else {
    out.sync();
  }
}

// Stages and commits one output on its own.
template <class Stage>
void writeAlone(const fs::path& file, Stage stage) {
  StagedFile out(file);
  stage(out);
  out.commit();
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

void checkPrimitiveIdExtension(const fs::path& file) {
  const std::string ext = lowerExtension(file);
  if (ext != ".tif" && ext != ".tiff" && ext != ".exr") {
    throw ImageError(file, "unsupported primitive-ID extension '" + file.extension().string() +
                               "' (use .tif, .tiff or .exr: they store 32-bit unsigned integers)");
  }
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

void writeImage(const raster::Framebuffer& fb, const fs::path& file, ColorEncoding encoding, int pngCompression,
                ExrColor exrColor) {
  imageFormatFor(file);  // an unknown extension fails before any check of the directory
  writeAlone(file, [&](StagedFile& out) { stageImage(fb, out, encoding, pngCompression, exrColor); });
}

void stageImage(const raster::Framebuffer& fb, StagedFile& out, ColorEncoding encoding, int pngCompression,
                ExrColor exrColor) {
  const ImageFormat format = imageFormatFor(out.destination());
  const int w = fb.width(), h = fb.height();
  const std::vector<glm::vec4>& colors = fb.colors();
  if (isEightBit(format)) {
    const bool srgb = encoding == ColorEncoding::Srgb;
    OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::UINT8);
    // Store colour as given: OpenImageIO would otherwise divide it by alpha,
    // assuming our buffer is premultiplied (it is not: nothing blends).
    spec.attribute("oiio:UnassociatedAlpha", 1);
    spec.attribute("oiio:ColorSpace", srgb ? "sRGB" : "Linear");
    const int level = std::clamp(pngCompression, 0, kMaxPngCompression);
    spec.attribute("compression", pngStrategy(level));
    spec.attribute("png:compressionLevel", level);
    spec.attribute("png:filter", kPngFilterUp);
    std::vector<std::uint8_t> band(std::size_t(w) * 4 * kPngBandRows);
    encodeInto(out, spec, [&](OIIO::ImageOutput& writer) {
      for (int y0 = 0; y0 < h; y0 += kPngBandRows) {
        const int y1 = std::min(h, y0 + kPngBandRows);
        quantizeRgba8(colors.data() + std::size_t(y0) * std::size_t(w), std::size_t(y1 - y0) * std::size_t(w), srgb,
                      band.data());
        if (!writer.write_scanlines(y0, y1, 0, OIIO::TypeDesc::UINT8, band.data())) return false;
      }
      return true;
    });
    return;
  }
  // Float formats: the framebuffer's values, bit for bit (glm::vec4 is four
  // contiguous floats, so the colour vector is already interleaved RGBA).
  // With ExrColor::Half the file's format is HALF and OpenImageIO converts
  // the float data on the way (Imath's float-to-half, round to nearest even).
  static_assert(sizeof(glm::vec4) == 4 * sizeof(float));
  const bool half = format == ImageFormat::Exr && exrColor == ExrColor::Half;
  OIIO::ImageSpec spec(w, h, 4, half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
  spec.attribute("oiio:ColorSpace", "Linear");
  if (format == ImageFormat::Exr) spec.attribute("compression", "zip");
  encodeInto(out, spec, wholeImage(OIIO::TypeDesc::FLOAT, colors.data()));
}

void writePrimitiveIds(const raster::Framebuffer& fb, const fs::path& file) {
  checkPrimitiveIdExtension(file);
  writeAlone(file, [&](StagedFile& out) { stagePrimitiveIds(fb, out); });
}

void stagePrimitiveIds(const raster::Framebuffer& fb, StagedFile& out) {
  const fs::path& file = out.destination();
  checkPrimitiveIdExtension(file);
  const std::string ext = lowerExtension(file);
  OIIO::ImageSpec spec(fb.width(), fb.height(), 1, OIIO::TypeDesc::UINT32);
  spec.channelnames = {"id"};
  if (ext == ".exr") spec.attribute("compression", "zip");
  encodeInto(out, spec, wholeImage(OIIO::TypeDesc::UINT32, fb.primitiveIds().data()));
}

void checkDepthExtension(const fs::path& file) {
  const std::string ext = lowerExtension(file);
  if (ext != ".tif" && ext != ".tiff" && ext != ".exr") {
    throw ImageError(file, "unsupported depth extension '" + file.extension().string() +
                               "' (use .exr, .tif or .tiff: they store 32-bit floats)");
  }
}

void stageDepth(const raster::Framebuffer& fb, StagedFile& out) {
  checkDepthExtension(out.destination());
  OIIO::ImageSpec spec(fb.width(), fb.height(), 1, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"Z"};
  if (lowerExtension(out.destination()) == ".exr") spec.attribute("compression", "zip");
  encodeInto(out, spec, wholeImage(OIIO::TypeDesc::FLOAT, fb.depths().data()));
}

void stageExrLayers(const raster::Framebuffer& fb, StagedFile& out, ExrColor color) {
  const fs::path& file = out.destination();
  if (lowerExtension(file) != ".exr") {
    throw ImageError(file, "unsupported extension '" + file.extension().string() + "' for all layers (use .exr)");
  }
  if (!fb.hasPrimitiveIds()) throw ImageError(file, "the framebuffer holds no primitive IDs");
  // One interleaved pixel per entry in each channel's own format (OpenEXR
  // stores each channel in its own type; OpenImageIO writes such a buffer
  // as is when given TypeDesc::UNKNOWN, "the file's formats").
  const bool half = color == ExrColor::Half;
  const OIIO::TypeDesc colorType = half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT;
  const std::size_t colorBytes = half ? 2 : 4;
  const std::size_t pixelBytes = 4 * colorBytes + sizeof(float) + sizeof(std::uint32_t);
  const std::size_t pixels = fb.colors().size();
  std::vector<unsigned char> data(pixels * pixelBytes);
  for (std::size_t i = 0; i < pixels; ++i) {
    unsigned char* p = data.data() + i * pixelBytes;
    OIIO::convert_pixel_values(OIIO::TypeDesc::FLOAT, &fb.colors()[i], colorType, p, 4);
    std::memcpy(p + 4 * colorBytes, &fb.depths()[i], sizeof(float));
    std::memcpy(p + 4 * colorBytes + sizeof(float), &fb.primitiveIds()[i], sizeof(std::uint32_t));
  }
  OIIO::ImageSpec spec(fb.width(), fb.height(), 6, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"R", "G", "B", "A", "Z", "id"};
  spec.channelformats = {colorType, colorType, colorType, colorType, OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::UINT32};
  spec.alpha_channel = 3;
  spec.z_channel = 4;
  spec.attribute("oiio:ColorSpace", "Linear");
  spec.attribute("compression", "zip");
  encodeInto(out, spec, wholeImage(OIIO::TypeDesc::UNKNOWN, data.data()));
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
