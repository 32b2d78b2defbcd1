// image_files.cpp — the output files through OpenImageIO (image_files.h).
#include "image_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>

namespace runner {

namespace fs = std::filesystem;

namespace {

std::string lowerExtension(const std::string& file) {
  std::string e = fs::path(file).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// An image encoded in memory by OpenImageIO, then written to a temporary file
// next to its destination (write, fsync and close all checked) and renamed
// over it by commit(). (In memory because OpenImageIO 2.4's PNG writer does
// not report failed writes.)
class PendingFile {
 public:
  PendingFile(const std::string& file, std::uint32_t width, std::uint32_t height,
              const std::vector<std::string>& channels, OIIO::TypeDesc type, const void* pixels)
      : file_(file) {
    OIIO::ImageSpec spec(int(width), int(height), int(channels.size()), type);
    spec.channelnames = channels;
    spec.alpha_channel = channels.size() == 4 ? 3 : -1;
    spec.attribute("oiio:ColorSpace", "Linear");
    // PNG stores unassociated alpha: say the values are so, or the writer
    // would divide them by alpha.
    if (lowerExtension(file) == ".png") spec.attribute("oiio:UnassociatedAlpha", 1);
    spec.attribute("DateTime", "");  // no time stamp (EXR capDate, TIFF DateTime): reproducible bytes
    if (lowerExtension(file) == ".exr") spec.attribute("compression", "zip");
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    void* proxy = &memory;
    spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    auto out = OIIO::ImageOutput::create(file);  // the extension picks the format
    if (!out) fail(file + ": " + OIIO::geterror());
    if (!out->supports("ioproxy")) fail(file + ": this format's writer cannot write to memory");
    if (!out->open(file, spec) || !out->write_image(type, pixels) || !out->close()) {
      fail(file + ": " + out->geterror());
    }
    std::string name = ".";  // ".NAME.PID.tmp" (appended: GCC 12 warns falsely on "." + string)
    name += fs::path(file).filename().string();
    name += '.';
    name += std::to_string(getpid());
    name += ".tmp";
    temp_ = (fs::path(file).parent_path() / name).string();
    const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) fail(file + ": cannot create " + temp_ + ": " + std::strerror(errno));
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int e = errno;
        ::close(fd);
        discard();  // (a constructor that throws runs no destructor)
        fail(file + ": write failed: " + std::strerror(e));
      }
      done += std::size_t(n);
    }
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
      const int e = errno;
      discard();
      fail(file + ": write failed: " + std::strerror(e));
    }
  }
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  ~PendingFile() { discard(); }
  void commit() {
    if (std::rename(temp_.c_str(), file_.c_str()) != 0) fail(file_ + ": rename failed: " + std::strerror(errno));
    temp_.clear();
  }

 private:
  void discard() {
    if (!temp_.empty()) std::remove(temp_.c_str());
    temp_.clear();
  }
  std::string file_, temp_;
};

}  // namespace

float clampUnit(float c) { return c > 0.0f ? (c < 1.0f ? c : 1.0f) : 0.0f; }

void writeImages(const Options& o, Frame& f) {
  const std::uint32_t w = f.width, h = f.height;
  std::vector<std::unique_ptr<PendingFile>> files;
  for (float& c : f.rgba) c = clampUnit(c);
  if (lowerExtension(o.color) == ".png") {
    // 8-bit linear: floor(255 c + 1/2) = round(c * 255), ties up, for c in
    // [0, 1] (Tessera's quantizer; not left to OpenImageIO's conversion).
    std::vector<std::uint8_t> bytes(f.rgba.size());
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = std::uint8_t(double(f.rgba[i]) * 255.0 + 0.5);
    files.push_back(std::make_unique<PendingFile>(o.color, w, h, std::vector<std::string>{"R", "G", "B", "A"},
                                                  OIIO::TypeDesc::UINT8, bytes.data()));
  } else {
    files.push_back(std::make_unique<PendingFile>(o.color, w, h, std::vector<std::string>{"R", "G", "B", "A"},
                                                  OIIO::TypeDesc::FLOAT, f.rgba.data()));
  }
  if (!o.depth.empty()) {
    files.push_back(std::make_unique<PendingFile>(o.depth, w, h, std::vector<std::string>{"Z"}, OIIO::TypeDesc::FLOAT,
                                                  f.depth.data()));
  }
  if (!o.ids.empty()) {
    if (f.ids.empty()) fail("--primitive-ids: this device drew no primitive IDs");
    files.push_back(std::make_unique<PendingFile>(o.ids, w, h, std::vector<std::string>{"id"}, OIIO::TypeDesc::UINT32,
                                                  f.ids.data()));
  }
  for (auto& file : files) file->commit();  // only once every file is encoded and on disk
}

}  // namespace runner
