#include "image/image_io.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include "image/image_codec.h"
#include "image/png_encoder.h"

namespace tessera::image {
namespace {

namespace fs = std::filesystem;
using codec::ImageDescription;
using codec::PixelType;


// The image module (image/image_codec.h), loaded on first use; its absence
// is an error naming the file being read or written.
const codec::Codec& codecFor(const fs::path& file) { return codec::imageCodecFor<ImageError>(file); }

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

// round(clamp(c, 0, 1) * 255) with ties away from zero, std::lround's
// rounding, without its libm call (lround was a third of a 1080p PNG's
// time). Exact: v = clampUnit(c) is a float, m 2^-k with m < 2^24, so
// x = 255 v has at most 32 significant bits and is exact in double. The sum
// x + 0.5 < 256.5 is rounded by at most 2^-45, so truncating it can differ
// from floor(x + 1/2) only if x lies within 2^-45 of some n - 1/2 without
// equalling it; but x - (n - 1/2) = (510 m - (2n - 1) 2^k) 2^-(k+1), and
// x >= 1/2 needs v >= 2^-9, so k <= 33 and a non-zero difference is at
// least 2^-34. An exact tie gives x + 0.5 = n exactly: n, as lround.
// It is raster::quantizeUnorm8 (raster::clampUnit of a float),
// so a ColorPlane::Unorm8 framebuffer holds the bytes this gives.
std::uint8_t quantizeLinear8(float c) { return raster::quantizeUnorm8(c); }

// sRGB: the encoded value is a general double, so lround rounds it.
std::uint8_t quantizeSrgb8(float c) { return std::uint8_t(std::lround(raster::clampUnit(srgbEncodeExact(raster::clampUnit(c))) * 255.0)); }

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


// Encodes the pixels of `request` (its description, dataType and pixels or
// bands) with the writer for the destination's extension into `out`'s
// temporary file, through the image module.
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
void encodeInto(StagedFile& out, codec::WriteRequest request) {
  // Reproducible bytes: an empty DateTime keeps OpenImageIO's TIFF and EXR
  // writers from stamping the current time (TIFF DateTime, EXR capDate).
  request.description.textAttributes.emplace_back("DateTime", "");
  request.destination = out.destination().string();
  request.toMemory = imageFormatFor(out.destination()) == ImageFormat::Png;
  request.target = out.temporary().string();
  const codec::WriteResult result = codecFor(out.destination()).write(request);
  if (!result.error.empty()) throw ImageError(out.destination(), result.error);
  if (request.toMemory) {
    out.write(result.encoded);
  } else {
    out.sync();
  }
}

// A request for the whole buffer `pixels` of `type` in one call.
codec::WriteRequest wholeImage(ImageDescription description, PixelType type, const void* pixels) {
  codec::WriteRequest request;
  request.description = std::move(description);
  request.dataType = type;
  request.pixels = pixels;
  return request;
}

// Stages and commits one output on its own.
template <class Stage>
void writeAlone(const fs::path& file, Stage stage) {
  StagedFile out(file);
  stage(out);
  out.commit();
}

codec::ReadResult readFile(const fs::path& file, bool idsAsUint32) {
  codec::ReadResult result = codecFor(file).read(file.string(), idsAsUint32);
  if (!result.error.empty()) throw ImageError(file, result.error);
  return result;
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

void loadImageModule(const fs::path& forFile) {
  if (imageFormatFor(forFile) != ImageFormat::Png) codecFor(forFile);  // PNG is encoded without it
}

bool isEightBit(ImageFormat format) { return format == ImageFormat::Png; }

float srgbEncode(float c) { return float(srgbEncodeExact(c)); }

void writeImage(const raster::Framebuffer& fb, const fs::path& file, ColorEncoding encoding, int pngCompression,
                ExrColor exrColor) {
  imageFormatFor(file);  // an unknown extension fails before any check of the directory
  writeAlone(file, [&](StagedFile& out) { stageImage(fb, out, encoding, pngCompression, exrColor); });
}

void stageImage(const raster::Framebuffer& fb, StagedFile& out, ColorEncoding encoding, int pngCompression,
                ExrColor exrColor, int pngThreads) {
  const ImageFormat format = imageFormatFor(out.destination());
  const int w = fb.width(), h = fb.height();
  if (fb.colorPlane() == raster::ColorPlane::Unorm8 && (!isEightBit(format) || encoding != ColorEncoding::Linear)) {
    throw std::logic_error("an RGBA8 framebuffer can only be written as a linear 8-bit image");
  }
  if (isEightBit(format)) {
    // PNG is encoded here (png_encoder.h), in bands on several threads, not
    // by OpenImageIO: rendering to PNG never loads the image module.
    const bool srgb = encoding == ColorEncoding::Srgb;
    const PngRowSource rows = [&](int y, std::uint8_t* scratch) -> const std::uint8_t* {
      const std::size_t first = std::size_t(y) * std::size_t(w);
      if (fb.colorPlane() == raster::ColorPlane::Unorm8) {
        // Already the file's bytes (r, g, b, a in memory order on a little-endian host).
        static_assert(std::endian::native == std::endian::little);
        return reinterpret_cast<const std::uint8_t*>(fb.rgba8Pixels().data() + first);
      }
      quantizeRgba8(fb.colors().data() + first, std::size_t(w), srgb, scratch);
      return scratch;
    };
    std::vector<std::uint8_t> file;
    try {
      file = encodePng(w, h, rows, {std::clamp(pngCompression, 0, kMaxPngCompression), srgb, pngThreads});
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      throw ImageError(out.destination(), e.what());
    }
    out.write(std::span<const unsigned char>(file.data(), file.size()));
    return;
  }
  // Float formats: the framebuffer's values, bit for bit (glm::vec4 is four
  // contiguous floats, so the colour vector is already interleaved RGBA).
  // With ExrColor::Half the file's format is HALF and OpenImageIO converts
  // the float data on the way (Imath's float-to-half, round to nearest even).
  static_assert(sizeof(glm::vec4) == 4 * sizeof(float));
  const bool half = format == ImageFormat::Exr && exrColor == ExrColor::Half;
  ImageDescription d = codec::describe(w, h, 4, half ? PixelType::Half : PixelType::Float);
  d.textAttributes.emplace_back("oiio:ColorSpace", "Linear");
  if (format == ImageFormat::Exr) d.textAttributes.emplace_back("compression", "zip");
  encodeInto(out, wholeImage(std::move(d), PixelType::Float, fb.colors().data()));
}

void writePrimitiveIds(const raster::Framebuffer& fb, const fs::path& file) {
  checkPrimitiveIdExtension(file);
  writeAlone(file, [&](StagedFile& out) { stagePrimitiveIds(fb, out); });
}

void stagePrimitiveIds(const raster::Framebuffer& fb, StagedFile& out) {
  const fs::path& file = out.destination();
  checkPrimitiveIdExtension(file);
  const std::string ext = lowerExtension(file);
  ImageDescription d = codec::describe(fb.width(), fb.height(), 1, PixelType::UInt32);
  d.channelNames = {"id"};
  if (ext == ".exr") d.textAttributes.emplace_back("compression", "zip");
  encodeInto(out, wholeImage(std::move(d), PixelType::UInt32, fb.primitiveIds().data()));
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
  ImageDescription d = codec::describe(fb.width(), fb.height(), 1, PixelType::Float);
  d.channelNames = {"Z"};
  if (lowerExtension(out.destination()) == ".exr") d.textAttributes.emplace_back("compression", "zip");
  encodeInto(out, wholeImage(std::move(d), PixelType::Float, fb.depths().data()));
}

void stageExrLayers(const raster::Framebuffer& fb, StagedFile& out, ExrColor color) {
  const fs::path& file = out.destination();
  if (lowerExtension(file) != ".exr") {
    throw ImageError(file, "unsupported extension '" + file.extension().string() + "' for all layers (use .exr)");
  }
  if (!fb.hasPrimitiveIds()) throw ImageError(file, "the framebuffer holds no primitive IDs");
  if (fb.colorPlane() != raster::ColorPlane::Float) throw ImageError(file, "the framebuffer holds no float colour");
  // One interleaved pixel per entry in each channel's own format (OpenEXR
  // stores each channel in its own type; OpenImageIO writes such a buffer
  // as is when given TypeDesc::UNKNOWN, "the file's formats").
  const bool half = color == ExrColor::Half;
  const codec::Codec& codec = codecFor(file);
  const PixelType colorType = half ? PixelType::Half : PixelType::Float;
  const std::size_t colorBytes = half ? 2 : 4;
  const std::size_t pixelBytes = 4 * colorBytes + sizeof(float) + sizeof(std::uint32_t);
  const std::size_t pixels = fb.colors().size();
  std::vector<unsigned char> data(pixels * pixelBytes);
  for (std::size_t i = 0; i < pixels; ++i) {
    unsigned char* p = data.data() + i * pixelBytes;
    if (half) {
      std::uint16_t h[4];
      codec.floatToHalf(&fb.colors()[i].r, h, 4);
      std::memcpy(p, h, sizeof h);
    } else {
      std::memcpy(p, &fb.colors()[i], 4 * sizeof(float));
    }
    std::memcpy(p + 4 * colorBytes, &fb.depths()[i], sizeof(float));
    std::memcpy(p + 4 * colorBytes + sizeof(float), &fb.primitiveIds()[i], sizeof(std::uint32_t));
  }
  ImageDescription d = codec::describe(fb.width(), fb.height(), 6, PixelType::Float);
  d.channelNames = {"R", "G", "B", "A", "Z", "id"};
  d.channelFormats = {colorType, colorType, colorType, colorType, PixelType::Float, PixelType::UInt32};
  d.alphaChannel = 3;
  d.zChannel = 4;
  d.textAttributes.emplace_back("oiio:ColorSpace", "Linear");
  d.textAttributes.emplace_back("compression", "zip");
  encodeInto(out, wholeImage(std::move(d), PixelType::Unknown, data.data()));
}

Image readImage(const fs::path& file) {
  codec::ReadResult r = readFile(file, false);
  Image image;
  image.width = r.description.width;
  image.height = r.description.height;
  image.channels = r.description.channels;
  image.pixels = std::move(r.pixels);
  return image;
}

PrimitiveIdImage readPrimitiveIds(const fs::path& file) {
  codec::ReadResult r = readFile(file, true);
  if (!r.isIds) {
    throw ImageError(file, "not a primitive-ID image (want one uint32 channel, found " +
                               std::to_string(r.description.channels) + " channel(s) of " + r.description.storedType +
                               ")");
  }
  PrimitiveIdImage image;
  image.width = r.description.width;
  image.height = r.description.height;
  image.ids = std::move(r.ids);
  return image;
}

}  // namespace tessera::image
