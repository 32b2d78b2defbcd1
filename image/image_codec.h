// image_codec.h — image file encoding, decoding and ImageBufAlgo's compare,
// behind a table of functions that lives in a shared module
// (libtessera_image_codec.so, image/oiio_codec.cpp) loaded with dlopen on
// first use. Only that module links OpenImageIO, whose ~260 shared libraries
// took ~97 % of `tessera --version`'s 0.4-0.7 s for the dynamic loader
// (docs/robustness.md, "Start-up"): now only a command that reads or writes
// an image pays for them, when it does.
// Pixels + a description -> a file (or its bytes in memory); a file -> its
// description and pixels. Every message is without the file's name (callers
// name it in their own error type).
// Does not: stage or rename files (scenes/output_file.h), choose formats.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tessera::codec {

// Channel value types (OpenImageIO's TypeDesc basetypes of the same names).
// Unknown as a data type: each channel in the description's own format.
enum class PixelType : int { Unknown, UInt8, UInt16, UInt32, Half, Float };

struct ImageDescription {
  int width = 0, height = 0, channels = 0;
  PixelType format = PixelType::Float;    // every channel's type, unless channelFormats
  std::vector<PixelType> channelFormats;  // per channel (OpenEXR stores each in its own type)
  std::vector<std::string> channelNames;  // empty: the writer's defaults (R, G, B, A, ...)
  int alphaChannel = -1, zChannel = -1;
  std::vector<std::pair<std::string, std::string>> textAttributes;  // e.g. {"compression", "zip"}
  std::vector<std::pair<std::string, int>> intAttributes;          // e.g. {"png:filter", 0x20}
  std::string storedType;  // read: the file's format as OpenImageIO names it ("uint8", "half", ...)
};

// A description of `channels` channels of `format`, nothing else set.
inline ImageDescription describe(int width, int height, int channels, PixelType format) {
  ImageDescription d;
  d.width = width;
  d.height = height;
  d.channels = channels;
  d.format = format;
  return d;
}

struct WriteRequest {
  std::string destination;  // the final name: its extension picks the writer
  std::string target;       // the file written (a temporary beside it); unused when toMemory
  bool toMemory = false;    // encode into WriteResult::encoded instead (writers with "ioproxy")
  bool memoryIfSupported = false;  // in memory when the writer can, else to `target` (WriteResult::inMemory says which)
  ImageDescription description;
  PixelType dataType = PixelType::Float;  // of `pixels`, interleaved, rows top to bottom
  const void* pixels = nullptr;
  // Instead of `pixels`, when bandRows > 0: the rows in bands, so that the
  // caller converts each band while it is in cache (image/image_io.cpp's
  // PNG): band(y0, y1) returns rows [y0, y1) of dataType, valid until the
  // next call; called for y0 = 0, bandRows, 2 bandRows, ... in order.
  int bandRows = 0;
  std::function<const void*(int y0, int y1)> band;
};

struct WriteResult {
  std::string error;                   // empty on success
  bool inMemory = false;               // the bytes are in `encoded` (else the file `target` was written)
  std::vector<unsigned char> encoded;  // the file's bytes, when toMemory
};

struct ReadResult {
  std::string error;  // empty on success: "cannot read image: ..." or "cannot read pixels: ..."
  ImageDescription description;
  bool isIds = false;               // one uint32 channel, read as such into `ids` (when asked)
  std::vector<float> pixels;        // otherwise every channel as float, integers normalized
  std::vector<std::uint32_t> ids;
};

// ImageBufAlgo::CompareResults of two float images of the same size.
struct CompareResult {
  double meanError = 0, rmsError = 0, psnr = 0, maxError = 0;
  int maxX = 0, maxY = 0, maxC = 0;
  std::uint64_t warnCount = 0, failCount = 0;
};
struct CompareRequest {
  const float* a = nullptr;
  const float* b = nullptr;
  int width = 0, height = 0, channels = 0;
  int channelBegin = 0, channelEnd = -1;  // -1: all channels
  float failThreshold = 0, warnThreshold = 0;
};

// The module's entry point returns this table; the version guards against a
// module from another build (both sides compile this header).
inline constexpr int kCodecVersion = 1;
struct Codec {
  int version;
  WriteResult (*write)(const WriteRequest& request);
  // idsAsUint32: a file of one uint32 channel is read into ReadResult::ids.
  ReadResult (*read)(const std::string& file, bool idsAsUint32);
  CompareResult (*compare)(const CompareRequest& request);
  // `count` floats to IEEE half (Imath's conversion: round to nearest even).
  void (*floatToHalf)(const float* in, std::uint16_t* out, std::size_t count);
};
inline constexpr const char* kCodecEntryPoint = "tessera_image_codec";
using CodecEntryPoint = const Codec* (*)(int version);

// The module could not be found or loaded: the message says where it was
// looked for and why each place failed.
struct CodecUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The table, loaded on the first call (thread-safe), from the first of:
// 1. TESSERA_CODEC_RELATIVE_DIR beside the running executable (bin/ ->
//    lib/tessera/: the build tree's and the install prefix's layout);
// 2. the executable's own directory;
// 3. the install prefix's lib/tessera/ as configured at build time;
// 4. the module's bare name: the executable's RUNPATH (the installed
//    package adds lib/tessera/ to its users'), LD_LIBRARY_PATH, ld.so.cache.
// Throws CodecUnavailable when none loads.
const Codec& imageCodec();

// imageCodec(), or Error(file, message) thrown when the module cannot be
// loaded: the error names the image file being read or written
// (image::FileError, compare::FileError).
template <class Error>
const Codec& imageCodecFor(const std::filesystem::path& file) {
  try {
    return imageCodec();
  } catch (const CodecUnavailable& e) {
    throw Error(file, e.what());
  }
}

// The module's file name.
inline constexpr const char* kCodecModuleName = "libtessera_image_codec.so";

}  // namespace tessera::codec
