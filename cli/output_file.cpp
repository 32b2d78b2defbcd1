// output_file.cpp — temporary file, fsync, close, rename; see output_file.h.
#include "cli/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

namespace tessera::cli {
namespace {

namespace fs = std::filesystem;

std::string errnoMessage(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

fs::path temporaryPathFor(const fs::path& file) {
  static std::atomic<unsigned> counter{0};
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + string.
  std::string name(".");
  name += file.stem().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  name += '-';
  name += std::to_string(counter.fetch_add(1));
  name += file.extension().string();
  return file.parent_path() / name;
}

// close() that reports its error but never retries: on Linux the descriptor
// is gone after close() even when it fails with EINTR.
bool closeChecked(int fd) { return ::close(fd) == 0; }

bool sameFile(const fs::path& a, const fs::path& b) {
  struct stat sa {};
  struct stat sb {};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) {
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  }
  // Absolute first: weakly_canonical leaves a relative path with no existing
  // prefix ("out.png") relative, but resolves "./out.png".
  std::error_code ea, eb;
  const fs::path absA = fs::absolute(a, ea).lexically_normal();
  const fs::path absB = fs::absolute(b, eb).lexically_normal();
  const fs::path ca = fs::weakly_canonical(absA, ea);
  const fs::path cb = fs::weakly_canonical(absB, eb);
  if (!ea && !eb) return ca == cb;
  // A path weakly_canonical cannot resolve (a symlink loop on the way): its spelling.
  return absA == absB;
}

}  // namespace

StagedFile::StagedFile(fs::path destination) : destination_(std::move(destination)) {
  std::error_code ec;
  const fs::path dir = destination_.parent_path().empty() ? fs::path(".") : destination_.parent_path();
  if (!fs::is_directory(dir, ec)) throw FileError(destination_, "directory " + dir.string() + " does not exist");
  if (fs::is_directory(destination_, ec)) throw FileError(destination_, "is a directory");
  temporary_ = temporaryPathFor(destination_);
}

StagedFile::StagedFile(StagedFile&& other) noexcept
    : destination_(std::move(other.destination_)),
      temporary_(std::move(other.temporary_)),
      committed_(std::exchange(other.committed_, true)) {}

StagedFile::~StagedFile() {
  if (!committed_) removeTemporary();
}

void StagedFile::removeTemporary() noexcept {
  if (temporary_.empty()) return;
  std::error_code ignored;
  fs::remove(temporary_, ignored);
}

void StagedFile::write(std::span<const unsigned char> bytes) {
  auto fail = [&](const std::string& message) {
    removeTemporary();
    throw FileError(destination_, message);
  };
  const int fd = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(errnoMessage(("cannot create " + temporary_.string()).c_str()));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // n == 0 cannot happen for a regular file; treat it as the error it would be.
      const std::string message = errnoMessage("write failed");
      ::close(fd);
      fail(message);
    }
    done += std::size_t(n);
  }
  if (::fsync(fd) != 0) {
    const std::string message = errnoMessage("write failed (fsync)");
    ::close(fd);
    fail(message);
  }
  if (!closeChecked(fd)) fail(errnoMessage("write failed (close)"));
}

void StagedFile::write(std::string_view text) {
  write(std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(text.data()), text.size()));
}

void StagedFile::sync() {
  auto fail = [&](const std::string& message) {
    removeTemporary();
    throw FileError(destination_, message);
  };
  const int fd = ::open(temporary_.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) fail(errnoMessage(("cannot reopen " + temporary_.string()).c_str()));
  if (::fsync(fd) != 0) {
    const std::string message = errnoMessage("write failed (fsync)");
    ::close(fd);
    fail(message);
  }
  if (!closeChecked(fd)) fail(errnoMessage("write failed (close)"));
}

void StagedFile::commit() {
  std::error_code ec;
  fs::rename(temporary_, destination_, ec);
  if (ec) {
    removeTemporary();
    throw FileError(destination_, "cannot rename " + temporary_.string() + " into place: " + ec.message());
  }
  committed_ = true;
}

std::optional<std::string> findPathConflict(std::span<const PathRole> outputs, std::span<const PathRole> inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    for (std::size_t j = i + 1; j < outputs.size(); ++j) {
      if (sameFile(outputs[i].path, outputs[j].path)) {
        return outputs[i].role + " (" + outputs[i].path.string() + ") and " + outputs[j].role + " (" +
               outputs[j].path.string() + ") name the same file";
      }
    }
    for (const PathRole& input : inputs) {
      if (sameFile(outputs[i].path, input.path)) {
        return outputs[i].role + " (" + outputs[i].path.string() + ") names " + input.role + " (" +
               input.path.string() + "), which would be overwritten";
      }
    }
  }
  return std::nullopt;
}

}  // namespace tessera::cli
