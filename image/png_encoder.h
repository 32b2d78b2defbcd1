// png_encoder.h — a PNG file of 8-bit RGBA rows, in memory (PNG
// specification, W3C 2003, 2nd edition = ISO/IEC 15948; zlib RFC 1950,
// deflate RFC 1951): the signature, IHDR (8-bit RGBA, no interlace), gAMA
// (plus sRGB and cHRM for sRGB-encoded pixels), the image data, IEND.
// Rows -> bytes of the file.
//
// Every row has the "Up" filter (type 2: each byte minus the byte above;
// the first row's "above" is zeros, spec §9.2): rendered frames are smooth
// vertically, and one fixed filter spares the per-row trial of all five.
// The zlib stream is compressed in bands of kPngBandRows rows on several
// threads: each band is an independent raw deflate stream that ends with a
// sync flush (an empty stored block: byte-aligned, not the final block),
// the last band with the final block, so the bands concatenate into one
// valid deflate stream (the way pigz parallelizes gzip); the stream's
// Adler-32 is the bands' combined with adler32_combine. Each band is one
// IDAT chunk. The bytes depend on the pixels, the level and kPngBandRows
// only: not on the thread count.
// Does not: write files (StagedFile does), quantize floats (the row source does).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace tessera::image {

inline constexpr int kPngBandRows = 64;

struct PngOptions {
  int level = 1;       // zlib level 0 (stored) .. 9; level 1 uses the run-length strategy Z_RLE
  bool srgb = false;   // sRGB-encoded pixels (gAMA 1/2.2 with sRGB and cHRM), else linear (gAMA 1.0)
  int threads = 1;     // threads for the bands (0 = all hardware threads)
};

// Row y's 4 * width bytes (r, g, b, a per pixel): either a pointer into the
// caller's image, or `scratch` (4 * width bytes) filled. Called from several
// threads at once, with a scratch of each caller's own.
using PngRowSource = std::function<const std::uint8_t*(int y, std::uint8_t* scratch)>;

// Throws std::invalid_argument for a size outside 1..2^31 - 1 or a level
// outside 0..9, std::runtime_error if zlib fails.
std::vector<std::uint8_t> encodePng(int width, int height, const PngRowSource& rows, const PngOptions& options);

}  // namespace tessera::image
