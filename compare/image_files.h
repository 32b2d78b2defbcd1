// image_files.h — reads the two images `tessera diff` compares, and writes
// its heat map, through OpenImageIO.
// Inputs: any file OpenImageIO reads (PNG, EXR, TIFF, ...), subimage 0.
// Outputs: compare::Image (normalized float) or compare::IdImage (uint32).
// The heat map is staged (cli/output_file.h): written to a temporary file
// beside its destination and renamed over it by the caller's commit().
// Does not: compare anything.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include "cli/output_file.h"
#include "compare/heat_map.h"
#include "compare/image_compare.h"

namespace tessera::compare {

// A file that cannot be read or written: the message starts with the file.
using cli::FileError;

// What a file holds.
struct ImageFile {
  bool isIds = false;  // one channel of uint32: a primitive-ID image (`ids`), else `color`
  Image color;
  IdImage ids;
  std::string storedType;  // as stored: "uint8", "uint16", "half", "float", "uint32", ...
};

// Reads `file`. Colour values are converted to float normalized to [0, 1]
// for integer files (8-bit: byte / 255, 16-bit: value / 65535), exactly as
// stored for float files; colour is never premultiplied or divided by alpha,
// and no transfer function is undone. Throws FileError.
ImageFile readImageFile(const std::filesystem::path& file);

// Reads a primitive-ID image (one uint32 channel, as `tessera render
// --primitive-ids` writes); throws FileError if `file` is anything else.
IdImage readIdFile(const std::filesystem::path& file);

// Reads a depth image: a file of one float channel (`tessera render
// --depth`), or the channel named "Z" of a file with several (`tessera
// render --exr-layers`); returned with that one channel. Throws FileError
// for a primitive-ID image or a file with neither.
Image readDepthFile(const std::filesystem::path& file);

// Encodes `image` as 8-bit RGB tagged sRGB, format by the destination's
// extension (.png is the natural choice), into `out`'s temporary file; the
// caller commits. Throws FileError naming the destination.
void stageRgb8Image(cli::StagedFile& out, const Rgb8Image& image);

}  // namespace tessera::compare
