// The PNG encoder (image/png_encoder.h) against the PNG specification,
// decoded here independently: the chunk layout and CRCs recomputed, the
// IDAT data inflated as one zlib stream by zlib's uncompress (which checks
// the stream's Adler-32 and that the deflate blocks of all bands form one
// stream with a final block), every row's filter byte and the "Up"
// reconstruction undone by hand; and the same file from any thread count.
// (OpenImageIO's libpng reads the files `tessera render` writes in the
// render command and image tests.)
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "image/png_encoder.h"

namespace tessera::image {
namespace {

std::uint32_t bigEndian32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | std::uint32_t(p[3]);
}

struct Chunk {
  std::string type;
  std::vector<std::uint8_t> data;
};

// The chunks of a PNG file, each CRC checked.
std::vector<Chunk> parseChunks(const std::vector<std::uint8_t>& file) {
  const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  EXPECT_GE(file.size(), 8u);
  EXPECT_EQ(std::memcmp(file.data(), signature, 8), 0);
  std::vector<Chunk> chunks;
  std::size_t at = 8;
  while (at + 12 <= file.size()) {
    const std::uint32_t length = bigEndian32(&file[at]);
    EXPECT_LE(at + 12 + length, file.size());
    if (at + 12 + length > file.size()) break;
    Chunk c{std::string(reinterpret_cast<const char*>(&file[at + 4]), 4),
            std::vector<std::uint8_t>(file.begin() + std::ptrdiff_t(at + 8), file.begin() + std::ptrdiff_t(at + 8 + length))};
    const uLong crc = crc32(0L, &file[at + 4], uInt(4 + length));
    EXPECT_EQ(bigEndian32(&file[at + 8 + length]), std::uint32_t(crc)) << c.type;
    chunks.push_back(std::move(c));
    at += 12 + length;
  }
  EXPECT_EQ(at, file.size());
  return chunks;
}

// The RGBA rows of an encoded file, decoded by hand (IHDR checked).
std::vector<std::uint8_t> decode(const std::vector<std::uint8_t>& file, int width, int height) {
  const std::vector<Chunk> chunks = parseChunks(file);
  EXPECT_GE(chunks.size(), 3u);
  EXPECT_EQ(chunks.front().type, "IHDR");
  EXPECT_EQ(chunks.back().type, "IEND");
  EXPECT_TRUE(chunks.back().data.empty());
  const std::vector<std::uint8_t>& ihdr = chunks.front().data;
  EXPECT_EQ(ihdr.size(), 13u);
  EXPECT_EQ(bigEndian32(&ihdr[0]), std::uint32_t(width));
  EXPECT_EQ(bigEndian32(&ihdr[4]), std::uint32_t(height));
  EXPECT_EQ(ihdr[8], 8);   // bit depth
  EXPECT_EQ(ihdr[9], 6);   // RGBA
  EXPECT_EQ(ihdr[12], 0);  // no interlace
  std::vector<std::uint8_t> stream;
  for (const Chunk& c : chunks) {
    if (c.type == "IDAT") stream.insert(stream.end(), c.data.begin(), c.data.end());
  }
  const std::size_t rowBytes = 4 * std::size_t(width);
  std::vector<std::uint8_t> filtered((rowBytes + 1) * std::size_t(height) + 1);  // one spare: too long a stream fails
  uLongf size = uLongf(filtered.size());
  EXPECT_EQ(uncompress(filtered.data(), &size, stream.data(), uLong(stream.size())), Z_OK);
  EXPECT_EQ(size, (rowBytes + 1) * std::size_t(height));
  std::vector<std::uint8_t> pixels(rowBytes * std::size_t(height));
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* in = &filtered[std::size_t(y) * (rowBytes + 1)];
    EXPECT_EQ(in[0], 2) << "row " << y << " filter";
    for (std::size_t i = 0; i < rowBytes; ++i) {
      const std::uint8_t above = y > 0 ? pixels[std::size_t(y - 1) * rowBytes + i] : 0;
      pixels[std::size_t(y) * rowBytes + i] = std::uint8_t(in[1 + i] + above);
    }
  }
  return pixels;
}

// An image with runs, gradients and noise, so every level has work to do.
std::vector<std::uint8_t> testImage(int width, int height) {
  std::mt19937 rng(5);
  std::vector<std::uint8_t> pixels(4 * std::size_t(width) * std::size_t(height));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = &pixels[4 * (std::size_t(y) * std::size_t(width) + std::size_t(x))];
      p[0] = std::uint8_t(x * 7 + y);
      p[1] = x < width / 2 ? 40 : std::uint8_t(rng());
      p[2] = std::uint8_t(y * 3);
      p[3] = 255;
    }
  }
  return pixels;
}

TEST(PngEncoder, DecodesToItsRowsAtEveryLevelAndThreadCount) {
  // 150 rows: two whole bands of kPngBandRows = 64 and a partial one.
  const int width = 37, height = 150;
  const std::vector<std::uint8_t> pixels = testImage(width, height);
  // Rows served both ways the source may: pointers into the image, and
  // copies into the encoder's scratch.
  const PngRowSource direct = [&](int y, std::uint8_t*) { return &pixels[4 * std::size_t(y) * std::size_t(width)]; };
  const PngRowSource copied = [&](int y, std::uint8_t* scratch) -> const std::uint8_t* {
    std::memcpy(scratch, &pixels[4 * std::size_t(y) * std::size_t(width)], 4 * std::size_t(width));
    return scratch;
  };
  for (int level : {0, 1, 2, 6, 9}) {
    const std::vector<std::uint8_t> one = encodePng(width, height, direct, {level, false, 1});
    EXPECT_EQ(decode(one, width, height), pixels) << "level " << level;
    for (int threads : {2, 3}) {
      EXPECT_EQ(encodePng(width, height, direct, {level, false, threads}), one) << level << " " << threads;
      EXPECT_EQ(encodePng(width, height, copied, {level, false, threads}), one) << level << " " << threads;
    }
  }
  // One row, one pixel: a single band.
  const std::vector<std::uint8_t> dot = {1, 2, 3, 4};
  EXPECT_EQ(decode(encodePng(1, 1, [&](int, std::uint8_t*) { return dot.data(); }, {}), 1, 1), dot);
}

TEST(PngEncoder, MarksLinearAndSrgbPixels) {
  const std::vector<std::uint8_t> pixels = testImage(8, 8);
  const PngRowSource rows = [&](int y, std::uint8_t*) { return &pixels[4 * 8 * std::size_t(y)]; };
  auto types = [](const std::vector<Chunk>& chunks) {
    std::string s;
    for (const Chunk& c : chunks) s += c.type + " ";
    return s;
  };
  const std::vector<Chunk> linear = parseChunks(encodePng(8, 8, rows, {1, false, 1}));
  EXPECT_EQ(types(linear), "IHDR gAMA IDAT IEND ");
  EXPECT_EQ(bigEndian32(linear[1].data.data()), 100000u);  // gamma 1.0
  const std::vector<Chunk> srgb = parseChunks(encodePng(8, 8, rows, {1, true, 1}));
  EXPECT_EQ(types(srgb), "IHDR gAMA sRGB cHRM IDAT IEND ");
  EXPECT_EQ(bigEndian32(srgb[1].data.data()), 45455u);  // spec §11.3.3.5's values for sRGB
  EXPECT_EQ(bigEndian32(srgb[3].data.data()), 31270u);  // D65 white x
}

TEST(PngEncoder, RejectsBadSizesAndLevels) {
  const std::vector<std::uint8_t> row(4, 0);
  const PngRowSource rows = [&](int, std::uint8_t*) { return row.data(); };
  EXPECT_THROW(encodePng(0, 1, rows, {}), std::invalid_argument);
  EXPECT_THROW(encodePng(1, 0, rows, {}), std::invalid_argument);
  EXPECT_THROW(encodePng(1, 1, rows, {10, false, 1}), std::invalid_argument);
  EXPECT_THROW(encodePng(1, 1, rows, {-1, false, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace tessera::image
