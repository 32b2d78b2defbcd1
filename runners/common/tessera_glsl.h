// tessera_glsl.h — `tessera glsl SCENE -o DIR [--size WxH]` run as a child
// process (an argument vector, no shell), into a temporary directory.
//
// Inputs: the tessera executable is $TESSERA, else `tessera` beside the
// runner (the directory of /proc/self/exe), as in Tessera's build/bin.
#pragma once

#include <filesystem>
#include <string>

namespace runner {

namespace fs = std::filesystem;

// A temporary directory ($TMPDIR/PREFIX-XXXXXX), removed with everything in
// it when this goes away.
struct TempDir {
  explicit TempDir(const std::string& prefix);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  fs::path path;
};

fs::path tesseraExecutable();

// Exports `scene` into `dir`. The child's stdout and stderr go to `log`, and
// into the error message when it fails (a summary line otherwise, not shown).
void runTesseraGlsl(const fs::path& scene, const fs::path& dir, const std::string& size, const fs::path& log);

std::string readFile(const fs::path& file);  // all its bytes; "FILE: cannot open: ..." on failure

}  // namespace runner
