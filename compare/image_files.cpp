#include "compare/image_files.h"

#include <utility>

#include "image/image_codec.h"

namespace tessera::compare {
namespace {

namespace fs = std::filesystem;

// The image module (image/image_codec.h), loaded on first use; its absence
// is an error naming the file being read or written.
const codec::Codec& codecFor(const fs::path& file) { return codec::imageCodecFor<FileError>(file); }

codec::ReadResult readFile(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw FileError(file, "no such file");
  if (fs::is_directory(file, ec)) throw FileError(file, "is a directory, not an image");
  // The module reads without (de)associating alpha: a comparison wants the stored values.
  codec::ReadResult r = codecFor(file).read(file.string(), true);
  if (!r.error.empty()) throw FileError(file, r.error);
  return r;
}

IdImage toIds(codec::ReadResult& r) {
  IdImage image;
  image.width = r.description.width;
  image.height = r.description.height;
  image.ids = std::move(r.ids);
  return image;
}

}  // namespace

ImageFile readImageFile(const fs::path& file) {
  codec::ReadResult r = readFile(file);
  const codec::ImageDescription& d = r.description;
  ImageFile out;
  out.storedType = d.storedType;
  if (r.isIds) {
    out.isIds = true;
    out.ids = toIds(r);
    return out;
  }
  Image& image = out.color;
  image.width = d.width;
  image.height = d.height;
  image.channels = d.channels;
  image.alphaChannel = d.alphaChannel;
  for (int c = 0; c < d.channels; ++c) {
    image.channelNames.push_back(c < int(d.channelNames.size()) ? d.channelNames[std::size_t(c)]
                                                                 : "channel" + std::to_string(c));
  }
  image.pixels = std::move(r.pixels);
  return out;
}

IdImage readIdFile(const fs::path& file) {
  codec::ReadResult r = readFile(file);
  if (!r.isIds) {
    throw FileError(file, "not a primitive-ID image (want one uint32 channel, found " +
                              std::to_string(r.description.channels) + " channel(s) of " + r.description.storedType +
                              ")");
  }
  return toIds(r);
}

Image readDepthFile(const fs::path& file) {
  ImageFile f = readImageFile(file);
  if (f.isIds) throw FileError(file, "a primitive-ID image (uint32), not a depth image");
  Image& image = f.color;
  if (image.channels == 1) return std::move(image);
  int z = -1;
  for (int c = 0; c < image.channels; ++c) {
    if (image.channelNames[std::size_t(c)] == "Z") z = c;
  }
  if (z < 0) {
    throw FileError(file, "not a depth image (want one channel, or a channel named Z; found " +
                              std::to_string(image.channels) + " channels)");
  }
  Image depth;
  depth.width = image.width;
  depth.height = image.height;
  depth.channels = 1;
  depth.channelNames = {"Z"};
  depth.pixels.resize(image.pixelCount());
  for (std::size_t p = 0; p < depth.pixels.size(); ++p) {
    depth.pixels[p] = image.pixels[p * std::size_t(image.channels) + std::size_t(z)];
  }
  return depth;
}

// Encoded into memory when the writer can (PNG, TIFF, EXR can) and the bytes
// written by StagedFile::write, which checks every write(), fsync() and
// close(): OpenImageIO 2.4's PNG writer does not report a failed write()
// (EFBIG on a full disk; see image/image_io.cpp). A heat map is 3 bytes a
// pixel, so the copy in memory is affordable. A writer without an in-memory
// mode writes the temporary itself, and StagedFile::sync checks the rest.
void stageRgb8Image(cli::StagedFile& out, const Rgb8Image& image) {
  static_assert(sizeof(Rgb8) == 3);
  const fs::path& file = out.destination();
  codec::WriteRequest request;
  request.destination = file.string();
  request.target = out.temporary().string();
  request.memoryIfSupported = true;
  request.description = codec::describe(image.width, image.height, 3, codec::PixelType::UInt8);
  request.description.textAttributes = {{"oiio:ColorSpace", "sRGB"},
                                        {"DateTime", ""}};  // no time stamp (OpenImageIO's TIFF and EXR writers add one otherwise)
  request.dataType = codec::PixelType::UInt8;
  request.pixels = image.pixels.data();
  const codec::WriteResult result = codecFor(file).write(request);
  if (!result.error.empty()) throw FileError(file, result.error);
  if (result.inMemory) {
    out.write(result.encoded);
  } else {
    out.sync();
  }
}

}  // namespace tessera::compare
