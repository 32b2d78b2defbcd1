// output_file.h — output files that never lose data. An output is written in
// full to a temporary file beside its destination (same directory, so the
// rename stays on one file system and is atomic), flushed with fsync and
// closed, every step's result checked; only then is it renamed over the
// destination. Several outputs are staged first and renamed afterwards, so a
// failure while writing any of them leaves every existing destination as it
// was. Also: the check that no output names an input or another output.
// Used by every command that writes files (render, diff, accuracy, glsl),
// so it lives in cli/, the lowest room they all share.
// Does not: encode images (image/image_io.h) or pick formats.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace tessera::cli {

// Any failure to read or write a file; the message starts with the file.
struct FileError : std::runtime_error {
  FileError(const std::filesystem::path& file, const std::string& message)
      : std::runtime_error(file.string() + ": " + message), file(file) {}
  std::filesystem::path file;
};

// One output on its way to `destination`. The constructor checks the
// destination (its directory exists; it is not itself a directory) and picks
// the temporary's name; no file is created before a write. The destructor
// removes the temporary unless commit() renamed it. Every failure is a
// FileError naming the destination.
class StagedFile {
 public:
  explicit StagedFile(std::filesystem::path destination);
  ~StagedFile();
  StagedFile(StagedFile&& other) noexcept;
  StagedFile& operator=(StagedFile&&) = delete;
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  const std::filesystem::path& destination() const { return destination_; }
  // ".STEM.tmp-PID-N.EXT" in the destination's directory: hidden, unique to
  // this process and object, same extension (OpenImageIO picks its writer by
  // extension).
  const std::filesystem::path& temporary() const { return temporary_; }

  // Makes `bytes` the whole temporary: created exclusively (O_EXCL, so never
  // through a planted symlink), written with write() until all is written,
  // fsync'd and closed, each result checked.
  void write(std::span<const unsigned char> bytes);
  void write(std::string_view text);

  // For a temporary that another writer (OpenImageIO) has written and closed
  // itself: reopens it, fsyncs and closes it, each checked, so that an error
  // found only at write-back (a full disk) is reported here.
  void sync();

  // Renames the written temporary over the destination.
  void commit();

 private:
  void removeTemporary() noexcept;
  std::filesystem::path destination_;
  std::filesystem::path temporary_;
  bool committed_ = false;
};

// A path given for some role: "-o", "--stats", "the scene file",
// "objects[2].mesh". Shown in messages.
struct PathRole {
  std::string role;
  std::filesystem::path path;
};

// A message naming the first two of `outputs` that are one file, or else the
// first output that is one of `inputs`; nothing when all are distinct. Two
// paths are one file when both exist with the same device and inode (so
// hard links, symlinks and "." / ".." spellings all count), or, when either
// cannot be stat'ed (not yet written), when std::filesystem::weakly_canonical
// gives equal paths.
std::optional<std::string> findPathConflict(std::span<const PathRole> outputs, std::span<const PathRole> inputs);

}  // namespace tessera::cli
