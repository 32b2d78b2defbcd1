// input_file.cpp — stat-based checks of input files; see input_file.h.
#include "scenes/input_file.h"

#include <cerrno>
#include <cstring>

namespace tessera::scenes {
namespace {

std::string kindOf(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

}  // namespace

std::string inputFileProblem(const struct stat& st, std::uintmax_t maxBytes) {
  if (S_ISDIR(st.st_mode)) return "is a directory";
  if (!S_ISREG(st.st_mode)) return "not a regular file (" + kindOf(st.st_mode) + ")";
  if (std::uintmax_t(st.st_size) > maxBytes) {
    return "file is " + std::to_string(st.st_size) + " bytes, more than the limit of " + std::to_string(maxBytes);
  }
  return {};
}

std::string inputFileProblem(const std::filesystem::path& path, std::uintmax_t maxBytes, std::uintmax_t* sizeOut) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return "not found";
    if (errno == ELOOP) return "symlink loop (too many levels of symbolic links)";
    return std::strerror(errno);
  }
  std::string problem = inputFileProblem(st, maxBytes);
  if (problem.empty() && sizeOut != nullptr) *sizeOut = std::uintmax_t(st.st_size);
  return problem;
}

}  // namespace tessera::scenes
