#include "image/png_encoder.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <utility>
#include <limits>
#include <stdexcept>
#include <string>

#include "raster/parallel.h"

namespace tessera::image {
namespace {

void appendBigEndian32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  const std::uint8_t bytes[4] = {std::uint8_t(v >> 24), std::uint8_t(v >> 16), std::uint8_t(v >> 8), std::uint8_t(v)};
  out.insert(out.end(), bytes, bytes + 4);
}

// A chunk (spec §5.3): length, type, data, CRC-32 of type and data.
void appendChunk(std::vector<std::uint8_t>& out, const char (&type)[5], const std::uint8_t* data, std::size_t size) {
  appendBigEndian32(out, std::uint32_t(size));
  const std::size_t typeAt = out.size();
  out.insert(out.end(), type, type + 4);
  if (size > 0) out.insert(out.end(), data, data + size);
  const uLong crc = crc32(0L, out.data() + typeAt, uInt(4 + size));
  appendBigEndian32(out, std::uint32_t(crc));
}

void appendChunk(std::vector<std::uint8_t>& out, const char (&type)[5], const std::vector<std::uint8_t>& data) {
  appendChunk(out, type, data.data(), data.size());
}

std::vector<std::uint8_t> bigEndian32s(std::initializer_list<std::uint32_t> values) {
  std::vector<std::uint8_t> out;
  for (std::uint32_t v : values) appendBigEndian32(out, v);
  return out;
}

// One band: its rows filtered with "Up", deflated as a raw stream.
struct Band {
  std::vector<std::uint8_t> deflated;
  uLong adler = 1;        // Adler-32 of the filtered bytes (1: of none)
  std::size_t bytes = 0;  // filtered bytes
};

// A worker's buffers and deflate state, reused for each band it takes:
// allocating and zero-filling them per band (and zlib's ~270 KiB of state)
// took a quarter of a 1080p frame's encoding (perf: memset, malloc, faults).
class BandCompressor {
 public:
  BandCompressor(int width, int level) : rowBytes_(4 * std::size_t(width)) {
    // windowBits -15: a raw deflate stream, no zlib header or trailer (the
    // file's one header and Adler-32 are written around the bands).
    if (deflateInit2(&z_, level, Z_DEFLATED, -15, 8, level == 1 ? Z_RLE : Z_DEFAULT_STRATEGY) != Z_OK) {
      throw std::runtime_error("PNG: zlib deflateInit2 failed");
    }
    const std::size_t filteredBytes = (rowBytes_ + 1) * std::size_t(kPngBandRows);
    filtered_ = std::make_unique_for_overwrite<std::uint8_t[]>(filteredBytes);
    // deflateBound covers Z_FINISH; a sync flush adds an empty stored block
    // (at most 5 bytes plus the bits pending before it): 16 spare bytes.
    deflatedCapacity_ = deflateBound(&z_, uLong(filteredBytes)) + 16;
    deflated_ = std::make_unique_for_overwrite<std::uint8_t[]>(deflatedCapacity_);
    above_ = std::make_unique_for_overwrite<std::uint8_t[]>(rowBytes_);
    current_ = std::make_unique_for_overwrite<std::uint8_t[]>(rowBytes_);
  }
  ~BandCompressor() { deflateEnd(&z_); }
  BandCompressor(const BandCompressor&) = delete;
  BandCompressor& operator=(const BandCompressor&) = delete;

  void compress(int y0, int y1, bool last, const PngRowSource& rows, Band& band) {
    std::uint8_t* above = above_.get();
    std::uint8_t* current = current_.get();
    const std::uint8_t* previous = above;
    if (y0 == 0) {
      std::memset(above, 0, rowBytes_);  // zeros above row 0 (spec §9.2)
    } else {
      previous = rows(y0 - 1, above);
    }
    std::uint8_t* out = filtered_.get();
    for (int y = y0; y < y1; ++y) {
      const std::uint8_t* row = rows(y, current);
      *out++ = 2;  // filter type Up
      for (std::size_t i = 0; i < rowBytes_; ++i) out[i] = std::uint8_t(row[i] - previous[i]);  // mod 256 (§9.2)
      out += rowBytes_;
      if (row == current) std::swap(above, current);  // the row just filled becomes the next "above"
      previous = row;
    }
    band.bytes = std::size_t(out - filtered_.get());
    band.adler = adler32(1L, filtered_.get(), uInt(band.bytes));

    if (deflateReset(&z_) != Z_OK) throw std::runtime_error("PNG: zlib deflateReset failed");
    z_.next_in = filtered_.get();
    z_.avail_in = uInt(band.bytes);
    z_.next_out = deflated_.get();
    z_.avail_out = uInt(deflatedCapacity_);
    const int rc = deflate(&z_, last ? Z_FINISH : Z_SYNC_FLUSH);
    const bool done = last ? rc == Z_STREAM_END : rc == Z_OK && z_.avail_in == 0 && z_.avail_out > 0;
    if (!done) throw std::runtime_error("PNG: zlib deflate failed (" + std::to_string(rc) + ")");
    band.deflated.assign(deflated_.get(), deflated_.get() + (deflatedCapacity_ - z_.avail_out));
  }

 private:
  std::size_t rowBytes_;
  z_stream z_{};
  std::unique_ptr<std::uint8_t[]> filtered_, deflated_, above_, current_;
  std::size_t deflatedCapacity_ = 0;
};

}  // namespace

std::vector<std::uint8_t> encodePng(int width, int height, const PngRowSource& rows, const PngOptions& options) {
  if (width < 1 || height < 1) {
    throw std::invalid_argument("PNG size " + std::to_string(width) + "x" + std::to_string(height) +
                                " must be at least 1x1");
  }
  if (options.level < 0 || options.level > 9) {
    throw std::invalid_argument("PNG compression level " + std::to_string(options.level) + " outside 0..9");
  }
  // zlib counts a band's bytes in uInt: rows of at most 2^31 / kPngBandRows bytes.
  if (std::size_t(width) * 4 + 1 > std::size_t(std::numeric_limits<int>::max()) / kPngBandRows) {
    throw std::invalid_argument("PNG width " + std::to_string(width) + " too large");
  }
  const int bandCount = (height + kPngBandRows - 1) / kPngBandRows;
  std::vector<Band> bands(static_cast<std::size_t>(bandCount));
  raster::TaskArena arena(options.threads);
  std::vector<std::unique_ptr<BandCompressor>> compressors(std::size_t(arena.threads()));  // per worker, on first use
  arena.parallelForWorkers(std::size_t(bandCount), 1, [&](std::size_t worker, std::size_t begin, std::size_t end) {
    if (!compressors[worker]) compressors[worker] = std::make_unique<BandCompressor>(width, options.level);
    for (std::size_t b = begin; b < end; ++b) {
      const int y0 = int(b) * kPngBandRows, y1 = std::min(height, y0 + kPngBandRows);
      compressors[worker]->compress(y0, y1, int(b) == bandCount - 1, rows, bands[b]);
    }
  });

  std::vector<std::uint8_t> file = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};  // §5.2
  std::size_t deflatedTotal = 0;
  for (const Band& band : bands) deflatedTotal += band.deflated.size();
  file.reserve(256 + deflatedTotal + 12 * std::size_t(bandCount));
  // IHDR (§11.2.2): width, height, bit depth 8, colour type 6 (RGBA),
  // compression 0, filter method 0, no interlace.
  std::vector<std::uint8_t> header = bigEndian32s({std::uint32_t(width), std::uint32_t(height)});
  header.insert(header.end(), {8, 6, 0, 0, 0});
  appendChunk(file, "IHDR", header);
  if (options.srgb) {
    // §11.3.3.5: an sRGB chunk with the gAMA and cHRM values of sRGB for
    // decoders that do not read sRGB (gamma 1/2.2 as 45455; the chromaticities
    // of the sRGB primaries and D65 white, times 100000).
    appendChunk(file, "gAMA", bigEndian32s({45455}));
    const std::uint8_t perceptual = 0;
    appendChunk(file, "sRGB", &perceptual, 1);
    appendChunk(file, "cHRM", bigEndian32s({31270, 32900, 64000, 33000, 30000, 60000, 15000, 6000}));
  } else {
    appendChunk(file, "gAMA", bigEndian32s({100000}));  // linear: gamma 1.0
  }
  uLong adler = 1;
  for (std::size_t b = 0; b < bands.size(); ++b) {
    std::vector<std::uint8_t> data;
    data.reserve(bands[b].deflated.size() + 6);
    // zlib header (RFC 1950): CM 8, 32 KiB window; FLEVEL 0 (fastest) for
    // level <= 1 else 2 (default), FCHECK making the 16-bit value a multiple of 31.
    if (b == 0) data.insert(data.end(), {0x78, std::uint8_t(options.level <= 1 ? 0x01 : 0x9C)});
    data.insert(data.end(), bands[b].deflated.begin(), bands[b].deflated.end());
    adler = b == 0 ? bands[b].adler : adler32_combine(adler, bands[b].adler, z_off_t(bands[b].bytes));
    if (b + 1 == bands.size()) appendBigEndian32(data, std::uint32_t(adler));
    appendChunk(file, "IDAT", data);
  }
  appendChunk(file, "IEND", nullptr, 0);
  return file;
}

}  // namespace tessera::image
