// `tessera accuracy` in-process: the CSV it appends, resuming, the markdown
// table, the heat map, and usage errors.
#include "reference/accuracy_command.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/help_check.h"
#include "tests/support/temp_dir.h"

namespace tessera::reference {
namespace {

namespace fs = std::filesystem;
using tessera::testing::TempDir;

struct Result {
  int status;
  std::string out, err;
};

Result run(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int status = runAccuracyCommand(args, out, err);
  return {status, out.str(), err.str()};
}

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

constexpr const char* kScene = R"({
  "image": {"width": 48, "height": 36, "background": [0.1, 0.1, 0.1, 1]},
  "camera": {"type": "perspective", "eye": [0, 0, 4], "target": [0, 0, 0], "fovy": 45},
  "lights": [{"position": [1, 2, 3, 1], "ambient": [0.1, 0.1, 0.1]}],
  "materials": {"m": {"diffuse": [1, 0.8, 0], "specular": [1, 1, 1], "shininess": 100}},
  "objects": [{"mesh": {"sphere": {"radius": 1}}, "material": "m"}]
})";

TEST(AccuracyCommand, AppendsRowsResumesAndWritesTheTable) {
  TempDir dir("accuracy");
  const fs::path scene = dir.path() / "s.json", csv = dir.path() / "a.csv", md = dir.path() / "a.md",
                 heat = dir.path() / "h.f32";
  std::ofstream(scene) << kScene;
  const std::vector<std::string> args = {scene.string(),      "--csv",        csv.string(), "--markdown",
                                         md.string(),         "--threads",    "1",          "--repeat",
                                         "1",                 "--paths",      "flat,phong", "--models",
                                         "blinn",             "--tessellations", "4x8,32x64", "--heat-map",
                                         "phong,blinn,32x64,double=" + heat.string()};
  Result r = run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("8/8"), std::string::npos) << r.err;  // the progress bar's last state
  std::vector<std::string> rows = lines(csv);
  ASSERT_EQ(rows.size(), 9u);  // header + 2 paths x 2 tessellations x 2 precisions
  EXPECT_EQ(rows[0].substr(0, 12), "scene,width,");
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i].substr(rows[i].size() - 2), ",0") << rows[i];
  EXPECT_EQ(lines(md).size(), 10u);
  ASSERT_TRUE(fs::exists(heat));
  EXPECT_EQ(fs::file_size(heat), std::string("48 36\n").size() + 48u * 36u * 4u);

  // Resume: nothing new is measured or appended.
  fs::remove(heat);
  r = run(std::vector<std::string>(args.begin(), args.end() - 2));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(lines(csv).size(), 9u);
  EXPECT_NE(r.err.find("0 case(s) measured"), std::string::npos) << r.err;
}

TEST(AccuracyArguments, ListsAndRepeats) {
  const AccuracyOptions o = parseAccuracyArguments(std::vector<std::string>{
      "s.json", "--csv", "a.csv", "--paths", "phong,flat", "--models=blinn", "--tessellations", "8x16,16x32",
      "--precisions", "double", "--repeat", "2", "--heat-map", "phong,blinn,8x16,double=h.bin"});
  EXPECT_EQ(o.paths, (std::vector<std::string>{"phong", "flat"}));
  EXPECT_EQ(o.models, (std::vector<std::string>{"blinn"}));
  ASSERT_EQ(o.tessellations.size(), 2u);
  EXPECT_EQ(o.tessellations[1].stacks, 16);
  EXPECT_EQ(o.tessellations[1].slices, 32);
  EXPECT_EQ(o.precisions, (std::vector<std::string>{"double"}));
  EXPECT_EQ(o.repeat, 2);
  EXPECT_EQ(o.heatCase, "phong,blinn,8x16,double");
  EXPECT_EQ(o.heatFile, std::filesystem::path("h.bin"));
  const AccuracyOptions d = parseAccuracyArguments(std::vector<std::string>{"s.json", "--csv", "a.csv"});
  EXPECT_EQ(d.repeat, 5);
  EXPECT_EQ(d.paths.size(), 4u);
  EXPECT_EQ(d.tessellations.size(), 8u);
  const Result repeated = run({"s.json", "--csv", "a.csv", "--paths", "phong", "--paths", "flat"});
  EXPECT_EQ(repeated.status, 2);
  EXPECT_EQ(repeated.err, "tessera: --paths is given more than once\n");
}

TEST(AccuracyCommand, UsageErrors) {
  EXPECT_EQ(run({}).status, 2);
  EXPECT_EQ(run({"s.json"}).status, 2);  // no --csv
  EXPECT_EQ(run({"s.json", "--csv", "a.csv", "--paths", "gourad"}).status, 2);
  EXPECT_EQ(run({"s.json", "--csv", "a.csv", "--tessellations", "8"}).status, 2);
  const Result help = run({"--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_TRUE(help.out.starts_with("usage: tessera accuracy SCENE.json --csv OUT.csv [options]\n")) << help.out;
  EXPECT_EQ(help.out, accuracyHelp());
}

// The generated help lists every option (written out here by hand), and the
// parser knows each one.
TEST(AccuracyArguments, HelpListsEveryOption) {
  tessera::testing::expectHelpListsExactly(accuracyHelp(),
                                           {"--csv", "--markdown", "--size", "--threads", "--repeat", "--paths",
                                            "--models", "--tessellations", "--precisions", "--heat-map", "-h",
                                            "--help"},
                                           [](const std::vector<std::string>& args) -> std::string {
                                             try {
                                               parseAccuracyArguments(args);
                                             } catch (const std::exception& e) {
                                               return e.what();
                                             }
                                             return "";
                                           });
}

}  // namespace
}  // namespace tessera::reference
