// child_import.h — runs a mesh import in a forked child process, so that a
// crash, a hang or a runaway allocation inside a third-party importer
// (assimp; fuzz/findings/) becomes an error naming the file instead of the
// end of `tessera`. The child sends the mesh's arrays back through a pipe.
// Import function + limits -> the mesh, or a message saying what the child
// did (its own error, out of memory, a signal, the time limit).
// Does not: know about assimp or scene files (the caller names them).
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "shading/lit_draw.h"

namespace tessera::scenes {

struct ChildLimits {
  double seconds = 60;  // wall time before the child is killed
  // Address space the child may add to what it inherits (RLIMIT_AS over the
  // parent's current size); 0: no limit. Not applied in sanitizer builds,
  // whose shadow memory reserves terabytes of address space.
  std::uint64_t memoryBytes = 0;
};

// Why the child gave no mesh: `message` is complete without the file's name
// (e.g. "the importer crashed (signal 11, SIGSEGV)").
struct ChildImportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Calls `import` in a child process (fork; the child runs only `import` and
// _exit, no atexit handlers, no stdio flush) and returns the mesh it built.
// An exception thrown by `import` in the child comes back as a
// ChildImportError with its what(), less `stripPrefix` when it starts with
// it (so that an InputError's "file: field: " is not doubled by the
// caller); std::bad_alloc as "out of memory while loading it". A child that
// is killed by a signal, exits without a mesh, or outlives limits.seconds
// (then it is killed) gives a ChildImportError saying so.
shading::Mesh importInChild(const std::function<shading::Mesh()>& import, const ChildLimits& limits,
                            const std::string& stripPrefix);

}  // namespace tessera::scenes
