// input_file.h — the checks every input file (scene, mesh) passes before it
// is opened: it must be a regular file (not a FIFO that blocks, a device
// that never ends, or a directory) no larger than a limit. Messages that say
// what the path is: "not found", "symlink loop", "is a directory", ...
// Does not: open or read anything.
#pragma once

#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <string>

namespace tessera::scenes {

// Why `path` cannot be read as an input of at most `maxBytes` bytes, or an
// empty string when it can (then `sizeOut`, when given, receives its size).
// Symlinks are followed. The message has no file name in it.
std::string inputFileProblem(const std::filesystem::path& path, std::uintmax_t maxBytes,
                             std::uintmax_t* sizeOut = nullptr);

// The same for an opened file's fstat result.
std::string inputFileProblem(const struct stat& st, std::uintmax_t maxBytes);

}  // namespace tessera::scenes
