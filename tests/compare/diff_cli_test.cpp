// `tessera diff` end to end through the built binary (TESSERA_CLI): images
// rendered by `tessera render` compared with each other, the help texts, and
// a write that fails (a file-size limit in the child, as a full disk would).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/cli_process.h"
#include "tests/support/contains.h"
#include "tests/support/temp_dir.h"

namespace {

using tessera::testing::CliResult;
using tessera::testing::contains;
using tessera::testing::runCli;
using tessera::testing::runCliWithFileSizeLimit;
using tessera::testing::readWholeFile;
using tessera::testing::TempDir;

TEST(DiffCli, HelpTexts) {
  TempDir dir("diff_cli_help");
  const CliResult top = runCli(dir, {"--help"});
  EXPECT_EQ(top.exitCode, 0);
  EXPECT_TRUE(contains(top.out, "usage: tessera diff A B [options]\n")) << top.out;
  const CliResult help = runCli(dir, {"diff", "--help"});
  EXPECT_EQ(help.exitCode, 0);
  EXPECT_TRUE(help.out.starts_with("usage: tessera diff A B [options]\n")) << help.out;
  const CliResult bad = runCli(dir, {"diff", "only-one.png"});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_TRUE(bad.err.starts_with("tessera diff: want two images")) << bad.err;
}

// --json and --diff-image are staged as render's outputs are: when a write
// fails (EFBIG under a 256-byte file-size limit, as ENOSPC on a full disk)
// the previous files stay as they were and no temporary is left; the JSON
// (several KiB) fails first, and then, alone, the heat map (a PNG of about
// 560 bytes: its header alone is 150). The error line on stderr (a file in
// the child's directory) stays under the limit.
TEST(DiffCli, AFailingWriteKeepsThePreviousFiles) {
  TempDir dir("diff_cli_fsize");
  ASSERT_EQ(runCli(dir, {"render", "-o", "a.png", "--size", "128x96"}).exitCode, 0);
  ASSERT_EQ(runCli(dir, {"render", "-o", "b.png", "--size", "128x96", "--srgb"}).exitCode, 0);
  std::ofstream(dir / "d.json") << "previous json";
  std::ofstream(dir / "d.png") << "previous image";
  const CliResult both =
      runCliWithFileSizeLimit(dir, {"diff", "a.png", "b.png", "--json", "d.json", "--diff-image", "d.png"}, 256);
  EXPECT_EQ(both.exitCode, 2) << both.err;
  EXPECT_TRUE(both.err.starts_with("tessera diff: d.json: write failed")) << both.err;
  const CliResult image = runCliWithFileSizeLimit(dir, {"diff", "a.png", "b.png", "--diff-image", "d.png"}, 256);
  EXPECT_EQ(image.exitCode, 2) << image.err;
  EXPECT_TRUE(image.err.starts_with("tessera diff: d.png: write failed")) << image.err;
  EXPECT_EQ(readWholeFile(dir / "d.json"), "previous json");
  EXPECT_EQ(readWholeFile(dir / "d.png"), "previous image");
  EXPECT_EQ(dir.entryCount(), 4u);  // a.png, b.png, d.json, d.png: no temporary
  // The limit is what fails: without it the same command replaces both.
  const CliResult ok = runCliWithFileSizeLimit(
      dir, {"diff", "a.png", "b.png", "--json", "d.json", "--diff-image", "d.png"}, RLIM_INFINITY);
  EXPECT_EQ(ok.exitCode, 1) << ok.err;  // the images differ: the test fails, the files are written
  EXPECT_TRUE(readWholeFile(dir / "d.json").starts_with("{")) << readWholeFile(dir / "d.json");
  EXPECT_TRUE(readWholeFile(dir / "d.png").starts_with("\x89PNG"));
}

// The same scene rendered twice is identical whatever the thread count
// (Tessera is deterministic); rendered with the sRGB curve it is not.
TEST(DiffCli, RenderTwiceAndCompare) {
  TempDir dir("diff_cli_render");
  for (const std::vector<std::string>& render : std::vector<std::vector<std::string>>{
           {"render", "-o", "a.png", "--size", "64x48", "--threads", "1", "--primitive-ids", "a_ids.tif"},
           {"render", "-o", "b.png", "--size", "64x48", "--threads", "2", "--primitive-ids", "b_ids.tif"},
           {"render", "-o", "s.png", "--size", "64x48", "--srgb"},
       }) {
    ASSERT_EQ(runCli(dir, render).exitCode, 0);
  }
  const CliResult same = runCli(dir, {"diff", "a.png", "b.png", "--test", "exact"});
  EXPECT_EQ(same.exitCode, 0) << same.out << same.err;
  EXPECT_TRUE(contains(same.out, "no difference")) << same.out;
  const CliResult ids = runCli(dir, {"diff", "a_ids.tif", "b_ids.tif"});
  EXPECT_EQ(ids.exitCode, 0) << ids.out << ids.err;
  EXPECT_TRUE(contains(ids.out, "primitive IDs, 64x48")) << ids.out;
  const CliResult srgb = runCli(dir, {"diff", "a.png", "s.png", "--mask-ids", "a_ids.tif", "b_ids.tif",
                                      "--diff-image", "d.png", "--json", "-"});
  EXPECT_EQ(srgb.exitCode, 1) << srgb.err;
  EXPECT_TRUE(contains(srgb.out, "\"passed\": false")) << srgb.out;
  EXPECT_TRUE(contains(srgb.err, "test threshold:1")) << srgb.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "d.png"));
}

}  // namespace
