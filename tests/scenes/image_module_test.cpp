// image_module_test.cpp — OpenImageIO only in the image module
// (image/image_codec.h), loaded on first use: the `tessera` binary does not
// load OpenImageIO at start-up (ld.so's own list of what it loads), answers
// --version and renders PNG without the module, says clearly that the
// module is missing when another image format is to be written (and writes
// nothing), and finds the module next to the binary. The binary is copied into a directory of its own for this,
// so the build tree's lib/tessera/ is out of its reach.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/cli_process.h"
#include "tests/support/contains.h"
#include "tests/support/temp_dir.h"

#ifndef TESSERA_CODEC_MODULE
#error "TESSERA_CODEC_MODULE, the path of libtessera_image_codec.so, is not defined"
#endif

namespace tessera::scenes {
namespace {

namespace fs = std::filesystem;
using tessera::testing::CliResult;
using tessera::testing::contains;
using tessera::testing::readWholeFile;
using tessera::testing::shellQuote;
using tessera::testing::TempDir;

// `prefix BINARY ARGS` in `dir`.
CliResult runIn(const TempDir& dir, const std::string& prefix, const fs::path& binary, const std::string& args) {
  const std::string command = "cd " + shellQuote(dir.path().string()) + " && " + prefix + " " +
                              shellQuote(binary.string()) + " " + args + " >cli.stdout 2>cli.stderr";
  const int status = std::system(command.c_str());
  CliResult r{WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), readWholeFile(dir / "cli.stdout"),
              readWholeFile(dir / "cli.stderr")};
  fs::remove(dir / "cli.stdout");
  fs::remove(dir / "cli.stderr");
  return r;
}

TEST(ImageModule, TesseraDoesNotLoadOpenImageIOAtStartUp) {
  TempDir dir("image_module_ldd");
  // What ldd prints: ld.so lists every library the binary loads at start-up.
  const CliResult r = runIn(dir, "env LD_TRACE_LOADED_OBJECTS=1", TESSERA_CLI, "");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "libc.so")) << r.out;  // the list is there
  EXPECT_FALSE(contains(r.out, "libOpenImageIO")) << r.out;
  EXPECT_FALSE(contains(r.out, "libOpenEXR")) << r.out;
}

TEST(ImageModule, MissingModuleIsAClearErrorAndFoundNextToTheBinary) {
  TempDir dir("image_module_missing");
  fs::create_directories(dir / "bin");
  const fs::path binary = dir / "bin" / "tessera";
  fs::copy_file(TESSERA_CLI, binary);

  const CliResult version = runIn(dir, "", binary, "--version");
  EXPECT_EQ(version.exitCode, 0) << version.err;
  EXPECT_TRUE(version.out.starts_with("tessera ")) << version.out;

  // PNG is encoded without the module (image/png_encoder.h).
  const CliResult png = runIn(dir, "", binary, "render -o out.png --size 16x16");
  EXPECT_EQ(png.exitCode, 0) << png.err;
  EXPECT_GT(fs::file_size(dir / "out.png"), 0u);

  const CliResult render = runIn(dir, "", binary, "render -o out.exr --size 16x16");
  EXPECT_EQ(render.exitCode, 1) << render.err;
  EXPECT_TRUE(contains(render.err, "out.exr: cannot load the image module libtessera_image_codec.so")) << render.err;
  EXPECT_TRUE(contains(render.err, (dir / "bin" / "libtessera_image_codec.so").string() + ": not found")) << render.err;
  EXPECT_FALSE(fs::exists(dir / "out.exr"));
  EXPECT_EQ(dir.entryCount(), 2u);  // bin/ and out.png only: no temporary left behind

  fs::copy_file(TESSERA_CODEC_MODULE, dir / "bin" / "libtessera_image_codec.so");
  const CliResult found = runIn(dir, "", binary, "render -o out.exr --size 16x16");
  EXPECT_EQ(found.exitCode, 0) << found.err;
  EXPECT_GT(fs::file_size(dir / "out.exr"), 0u);
}

}  // namespace
}  // namespace tessera::scenes
