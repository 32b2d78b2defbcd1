// compare/diff_command's options: the generated help lists every option
// (and the parser knows each), the test specs, every option with the images
// in any order, and repeated or incomplete options named in the usage error.
#include "compare/diff_command.h"

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/contains.h"
#include "tests/support/help_check.h"

namespace tessera::compare {
namespace {

namespace fs = std::filesystem;
using tessera::testing::contains;

// The generated help lists every option (written out here by hand) and
// every test spec, and the parser knows each option.
TEST(DiffCommand, HelpListsEveryOption) {
  std::ostringstream out, err;
  EXPECT_EQ(runDiff({"--help"}, out, err), kDiffPass);
  EXPECT_EQ(out.str(), diffHelp());
  EXPECT_TRUE(out.str().starts_with("usage: tessera diff A B [options]\n")) << out.str();
  for (const char* option : {"--mask alpha", "--mask-ids A_IDS B_IDS", "threshold:T", "deviation:T,N", "fuzzy:E",
                             "psnr:DB", "exact"}) {
    EXPECT_TRUE(contains(out.str(), option)) << option;
  }
  tessera::testing::expectHelpListsExactly(diffHelp(),
                                           {"--test", "--threshold", "--mask", "--mask-ids", "--mask-same-ids", "--ids",
                                            "--depth", "--tie-depth", "--ties", "--json", "--diff-image", "-h",
                                            "--help"},
                                           tessera::testing::messageOf([](const std::vector<std::string>& args) {
                                             return parseDiffArguments(args);
                                           }));
}

TEST(DiffCommand, ParsesTestSpecs) {
  EXPECT_EQ(parseDiffTest("psnr:60").kind, DiffTest::Kind::Psnr);
  EXPECT_EQ(parseDiffTest("psnr:60").minPsnr, 60.0);
  EXPECT_EQ(parseDiffTest("threshold:2,2,2,0").threshold, (std::vector<int>{2, 2, 2, 0}));
  const DiffTest d = parseDiffTest("deviation:2,1");
  EXPECT_EQ(d.kind, DiffTest::Kind::Deviation);
  EXPECT_EQ(d.threshold, std::vector<int>{2});
  EXPECT_EQ(d.maxDeviation, 1);
  EXPECT_EQ(parseDiffTest("fuzzy:0.05").maxFuzzyError, 0.05);
  EXPECT_EQ(parseDiffTest("exact").kind, DiffTest::Kind::Exact);
  EXPECT_THROW(parseDiffTest("exact:1"), DiffUsageError);
  const DiffOptions o = parseDiffArguments(std::vector<std::string>{"a.png", "b.png"});
  EXPECT_EQ(o.test.spec, "threshold:1");  // the documented default
  EXPECT_EQ(o.thresholdTexts, (std::vector<std::string>{"0", "1/255", "8/255"}));
}

// The message parseDiffArguments throws for `args`, or "" when it accepts them.
std::string diffUsageError(const std::vector<std::string>& args) {
  try {
    parseDiffArguments(args);
  } catch (const DiffUsageError& e) {
    return e.what();
  }
  return "";
}

TEST(DiffArguments, EveryOptionAndTheImagesInAnyOrder) {
  const DiffOptions o = parseDiffArguments(std::vector<std::string>{
      "--mask-ids", "a_ids.tif", "b_ids.tif", "a.png", "--test=deviation:2,1", "--threshold", "0,1/255",
      "--mask", "alpha", "--json", "-", "--diff-image", "d.png", "b.png"});
  EXPECT_EQ(o.a, fs::path("a.png"));  // --mask-ids takes exactly two files, so a.png is the first image
  EXPECT_EQ(o.b, fs::path("b.png"));
  ASSERT_TRUE(o.maskIds);
  EXPECT_EQ(o.maskIds->first, fs::path("a_ids.tif"));
  EXPECT_EQ(o.maskIds->second, fs::path("b_ids.tif"));
  EXPECT_TRUE(o.testGiven);
  EXPECT_EQ(o.test.kind, DiffTest::Kind::Deviation);
  EXPECT_EQ(o.thresholds, (std::vector<double>{0.0, 1.0 / 255.0}));
  EXPECT_TRUE(o.maskAlpha);
  EXPECT_EQ(o.json, "-");
  EXPECT_EQ(o.diffImage, fs::path("d.png"));
  EXPECT_FALSE(o.ids);
  const DiffOptions ids = parseDiffArguments(std::vector<std::string>{"a.tif", "b.tif", "--ids"});
  EXPECT_TRUE(ids.ids);
  EXPECT_EQ(ids.test.kind, DiffTest::Kind::Exact);  // the only test of ID images
  EXPECT_TRUE(parseDiffArguments(std::vector<std::string>{"--help"}).help);
}

// Repeated options are usage errors naming the option (issue 10), as are
// options missing their values.
TEST(DiffArguments, RepeatedOrIncompleteOptionsNameTheOption) {
  EXPECT_EQ(diffUsageError({"a.png", "b.png", "--test", "exact", "--test", "psnr:40"}),
            "--test is given more than once");
  EXPECT_EQ(diffUsageError({"a.png", "b.png", "--ids", "--ids"}), "--ids is given more than once");
  EXPECT_EQ(diffUsageError({"a.png", "b.png", "--mask-ids", "x", "y", "--mask-ids", "x", "y"}),
            "--mask-ids is given more than once");
  EXPECT_EQ(diffUsageError({"a.png", "b.png", "--mask-ids", "x"}),
            "--mask-ids needs 2 values (see tessera diff --help)");
  EXPECT_EQ(diffUsageError({"a.png", "b.png", "--json"}), "--json needs a value (see tessera diff --help)");
  EXPECT_EQ(diffUsageError({"a.png", "b.png", "--bogus"}), "unknown option '--bogus' (see tessera diff --help)");
  EXPECT_EQ(diffUsageError({"a.png", "b.png", "--ids=yes"}), "--ids takes no value (see tessera diff --help)");
  EXPECT_EQ(diffUsageError({"a.png", "b.png", "c.png"}), "want two images A B, got 3 (see tessera diff --help)");
}

}  // namespace
}  // namespace tessera::compare
