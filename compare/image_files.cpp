#include "compare/image_files.h"

#include <memory>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "compare/oiio_threads.h"

namespace tessera::compare {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<OIIO::ImageInput> openForReading(const fs::path& file) {
  configureOiioThreads();
  std::error_code ec;
  if (!fs::exists(file, ec)) throw FileError(file, "no such file");
  if (fs::is_directory(file, ec)) throw FileError(file, "is a directory, not an image");
  // Without this hint OpenImageIO premultiplies colour by alpha when it reads
  // a PNG (or a TIFF with unassociated alpha); a comparison wants the stored values.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(file.string(), &config);
  if (!in) throw FileError(file, "cannot read image: " + OIIO::geterror());
  return in;
}

bool isIdSpec(const OIIO::ImageSpec& spec) { return spec.nchannels == 1 && spec.format == OIIO::TypeDesc::UINT32; }

IdImage readIds(const fs::path& file, OIIO::ImageInput& in) {
  const OIIO::ImageSpec& spec = in.spec();
  IdImage image;
  image.width = spec.width;
  image.height = spec.height;
  image.ids.resize(std::size_t(spec.width) * std::size_t(spec.height));
  if (!in.read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT32, image.ids.data())) {
    throw FileError(file, "cannot read pixels: " + in.geterror());
  }
  return image;
}

}  // namespace

ImageFile readImageFile(const fs::path& file) {
  std::unique_ptr<OIIO::ImageInput> in = openForReading(file);
  const OIIO::ImageSpec& spec = in->spec();
  ImageFile out;
  out.storedType = spec.format.c_str();
  if (isIdSpec(spec)) {
    out.isIds = true;
    out.ids = readIds(file, *in);
    in->close();
    return out;
  }
  Image& image = out.color;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.alphaChannel = spec.alpha_channel;
  for (int c = 0; c < spec.nchannels; ++c) {
    image.channelNames.push_back(c < int(spec.channelnames.size()) ? spec.channelnames[std::size_t(c)]
                                                                    : "channel" + std::to_string(c));
  }
  image.pixels.resize(image.pixelCount() * std::size_t(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data())) {
    throw FileError(file, "cannot read pixels: " + in->geterror());
  }
  in->close();
  return out;
}

IdImage readIdFile(const fs::path& file) {
  std::unique_ptr<OIIO::ImageInput> in = openForReading(file);
  const OIIO::ImageSpec& spec = in->spec();
  if (!isIdSpec(spec)) {
    throw FileError(file, "not a primitive-ID image (want one uint32 channel, found " +
                              std::to_string(spec.nchannels) + " channel(s) of " + spec.format.c_str() + ")");
  }
  IdImage image = readIds(file, *in);
  in->close();
  return image;
}

// Encoded into memory when the writer can (PNG, TIFF, EXR can) and the bytes
// written by StagedFile::write, which checks every write(), fsync() and
// close(): OpenImageIO 2.4's PNG writer does not report a failed write()
// (EFBIG on a full disk; see scenes/image_io.cpp). A heat map is 3 bytes a
// pixel, so the copy in memory is affordable. A writer without an in-memory
// mode writes the temporary itself, and StagedFile::sync checks the rest.
void stageRgb8Image(cli::StagedFile& out, const Rgb8Image& image) {
  const fs::path& file = out.destination();
  configureOiioThreads();
  std::unique_ptr<OIIO::ImageOutput> writer = OIIO::ImageOutput::create(file.string());
  if (!writer) throw FileError(file, "no OpenImageIO writer for this extension: " + OIIO::geterror());
  OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  spec.attribute("DateTime", "");  // no time stamp (OpenImageIO's TIFF and EXR writers add one otherwise)
  static_assert(sizeof(Rgb8) == 3);
  std::vector<unsigned char> encoded;
  OIIO::Filesystem::IOVecOutput memory(encoded);
  const bool inMemory = writer->supports("ioproxy") && writer->set_ioproxy(&memory);
  const std::string target = inMemory ? file.string() : out.temporary().string();
  if (!writer->open(target, spec)) throw FileError(file, "cannot open for writing: " + writer->geterror());
  if (!writer->write_image(OIIO::TypeDesc::UINT8, image.pixels.data())) {
    const std::string error = writer->geterror();
    writer->close();
    throw FileError(file, "write failed: " + error);
  }
  if (!writer->close()) throw FileError(file, "write failed on close: " + writer->geterror());
  writer.reset();
  if (inMemory) {
    out.write(encoded);
  } else {
    out.sync();
  }
}

}  // namespace tessera::compare
