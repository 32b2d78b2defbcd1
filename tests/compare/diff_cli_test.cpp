// `tessera diff` end to end through the built binary (TESSERA_CLI): images
// rendered by `tessera render` compared with each other, and the help texts.
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace {

using tessera::testing::TempDir;

struct CliResult {
  int exitCode;
  std::string out, err;
};

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `tessera ARGS...` in `dir`.
CliResult runCli(const TempDir& dir, const std::vector<std::string>& args) {
  std::string command = "cd ";
  command += shellQuote(dir.path().string());
  command += " && ";
  command += shellQuote(TESSERA_CLI);
  for (const std::string& a : args) {
    command += ' ';
    command += shellQuote(a);
  }
  command += " >cli.stdout 2>cli.stderr";
  const int status = std::system(command.c_str());
  CliResult r{WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), readFile(dir / "cli.stdout"),
              readFile(dir / "cli.stderr")};
  std::filesystem::remove(dir / "cli.stdout");
  std::filesystem::remove(dir / "cli.stderr");
  return r;
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

TEST(DiffCli, HelpTexts) {
  TempDir dir("diff_cli_help");
  const CliResult top = runCli(dir, {"--help"});
  EXPECT_EQ(top.exitCode, 0);
  EXPECT_TRUE(contains(top.out, "tessera diff A B")) << top.out;
  const CliResult help = runCli(dir, {"diff", "--help"});
  EXPECT_EQ(help.exitCode, 0);
  EXPECT_TRUE(help.out.starts_with("usage: tessera diff A B [options]")) << help.out;
  const CliResult bad = runCli(dir, {"diff", "only-one.png"});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_TRUE(bad.err.starts_with("tessera diff: want two images")) << bad.err;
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
