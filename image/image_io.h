// image_io.h — writes the framebuffer's colour and primitive-ID buffers to
// image files through OpenImageIO, and reads such files back (for tests and
// image comparison). The format follows the file extension.
// Every write goes through a StagedFile (cli/output_file.h): a temporary file in
// the destination's directory, written, fsync'd and closed with every error
// checked, renamed over the destination only once complete, so a failure
// never leaves a half-written image (and the temporary file is removed).
// Does not: tone-map, dither, or resample.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "raster/framebuffer.h"
#include "cli/output_file.h"

namespace tessera::image {

// The staged-output protocol of every command (cli/output_file.h), under the
// names scenes/ has always used.
using cli::FileError;
using cli::findPathConflict;
using cli::PathRole;
using cli::StagedFile;

// Any failure to write or read an image: the message starts with the file.
using ImageError = FileError;

// How 8-bit colour values are encoded. The framebuffer holds linear light.
//   Linear: byte = round(clamp(c, 0, 1) * 255)            (the default)
//   Srgb:   byte = round(clamp(srgbEncode(c), 0, 1) * 255), with the
//           IEC 61966-2-1 transfer function (see srgbEncode).
// Alpha is never encoded: it is always written linearly.
enum class ColorEncoding { Linear, Srgb };

// Where an EXR stores colour: 32-bit float (exact) or, on request (--half),
// 16-bit half float (OpenEXR's HALF: each value rounded to the nearest
// half, ties to even; values beyond 65504 become infinity).
enum class ExrColor { Float, Half };

// Every file is reproducible: the same framebuffer gives the same bytes.
// OpenImageIO's TIFF and EXR writers stamp the time of writing (TIFF
// DateTime, EXR capDate) unless the spec's DateTime is empty, which is what
// these writers set; none writes a Software tag or a host name.
// Every file stores row 0 first, the top row of the image (y down, as the
// framebuffer), in every format (PNG rows top to bottom, TIFF orientation
// top-left, EXR increasing-y line order from data window row 0).
//
// What each extension (case-insensitive) writes:
//   .png           RGBA, 8 bits per channel, with the chosen encoding; tagged
//                  as linear (gAMA 1.0) or sRGB so viewers can display it.
//   .exr           RGBA, 32-bit float per channel (or half, ExrColor::Half),
//                  always linear, exactly the framebuffer's values when
//                  float, ZIP compression.
//   .tif / .tiff   RGBA, 32-bit float per channel, always linear, exact.
// Colour and alpha are written as they are in the framebuffer (never
// premultiplied or un-premultiplied on the way).
enum class ImageFormat { Png, Exr, Tiff };

// The format the extension of `file` selects; throws ImageError for any other
// extension (naming the supported ones).
ImageFormat imageFormatFor(const std::filesystem::path& file);

// True when the format stores 8-bit values (where ColorEncoding matters).
bool isEightBit(ImageFormat format);

// Loads the image module (image/image_codec.h) now if writing `forFile`
// needs it (every format but PNG, which png_encoder.h encodes), which the
// first image read or write would otherwise do: `tessera render` calls it
// for each output after the frames, so that the output stage's time does not
// include OpenImageIO's load. Throws ImageError naming `forFile` when it cannot.
void loadImageModule(const std::filesystem::path& forFile);

// IEC 61966-2-1 sRGB transfer function (linear -> encoded), for c in [0, 1]:
//   12.92 c                      if c <= 0.0031308
//   1.055 c^(1/2.4) - 0.055      otherwise
float srgbEncode(float c);

// PNG encoding (png_encoder.h): the zlib level (0 = stored; 1 = fastest,
// with zlib's run-length strategy Z_RLE; 2 .. 9 = zlib's LZ77 levels, 9
// smallest) and the row filter, always "up" (docs/performance.md, "PNG output").
inline constexpr int kDefaultPngCompression = 1;
inline constexpr int kMaxPngCompression = 9;

// Writes the colour buffer. Throws ImageError naming `file` on failure.
void writeImage(const raster::Framebuffer& fb, const std::filesystem::path& file,
                ColorEncoding encoding = ColorEncoding::Linear, int pngCompression = kDefaultPngCompression,
                ExrColor exrColor = ExrColor::Float);

// Writes the colour buffer into `out`'s temporary file (format by the
// destination's extension) without renaming it into place: the caller
// commits it, possibly together with other outputs. Throws ImageError.
// A PNG is encoded on pngThreads threads (0: all hardware threads; the
// bytes do not depend on it).
void stageImage(const raster::Framebuffer& fb, StagedFile& out, ColorEncoding encoding = ColorEncoding::Linear,
                int pngCompression = kDefaultPngCompression, ExrColor exrColor = ExrColor::Float,
                int pngThreads = 0);

// Writes the primitive-ID buffer: one uint32 channel per pixel, the input
// triangle index, raster::kNoPrimitive (0xFFFFFFFF) where none. Only .tif /
// .tiff (32-bit unsigned samples) and .exr (a UINT channel named "id").
// Throws ImageError naming `file` on failure or another extension.
void writePrimitiveIds(const raster::Framebuffer& fb, const std::filesystem::path& file);

// As writePrimitiveIds, into `out`'s temporary file, not yet committed.
void stagePrimitiveIds(const raster::Framebuffer& fb, StagedFile& out);

// Writes the depth buffer into `out`'s temporary file, not yet committed:
// one 32-bit float channel named "Z" (.exr, ZIP) or one float sample per
// pixel (.tif / .tiff), exactly the framebuffer's window depth, rows top to
// bottom. Throws ImageError for another extension or on failure.
void stageDepth(const raster::Framebuffer& fb, StagedFile& out);

// Throws ImageError unless `file` ends in .exr, .tif or .tiff (the formats
// of 32-bit float depth and 32-bit unsigned IDs).
void checkDepthExtension(const std::filesystem::path& file);

// Writes one EXR (ZIP) with every plane of the framebuffer, into `out`'s
// temporary file, not yet committed: channels "R", "G", "B", "A" (float or
// half, `color`), "Z" (float, the window depth) and "id" (OpenEXR UINT, the
// primitive ID; raster::kNoPrimitive where none). The framebuffer must hold
// primitive IDs. Throws ImageError for another extension than .exr or on failure.
void stageExrLayers(const raster::Framebuffer& fb, StagedFile& out, ExrColor color = ExrColor::Float);

// A decoded image: channels interleaved, rows top to bottom.
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> pixels;  // 8-bit files decode to byte / 255; no transfer function is undone

  float at(int x, int y, int channel) const {
    return pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(channels) +
                  std::size_t(channel)];
  }
};

// Reads any image OpenImageIO can read, without alpha (de)association.
// Throws ImageError naming `file`.
Image readImage(const std::filesystem::path& file);

// A decoded primitive-ID image, row-major, rows top to bottom.
struct PrimitiveIdImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint32_t> ids;

  std::uint32_t at(int x, int y) const { return ids[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

// Reads a file written by writePrimitiveIds (one uint32 channel); throws
// ImageError naming `file` if it is not one.
PrimitiveIdImage readPrimitiveIds(const std::filesystem::path& file);

}  // namespace tessera::image
