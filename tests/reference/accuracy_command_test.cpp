// `tessera accuracy` in-process: the CSV it appends, resuming, the markdown
// table, the heat map, and usage errors; through the built binary, a write
// that fails (a file-size limit in the child, as a full disk would).
#include "reference/accuracy_command.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/cli_process.h"
#include "tests/support/help_check.h"
#include "tests/support/in_process.h"
#include "tests/support/temp_dir.h"

namespace tessera::reference {
namespace {

namespace fs = std::filesystem;
using tessera::testing::TempDir;
using tessera::testing::readWholeFile;

using Result = tessera::testing::CommandResult;

Result run(const std::vector<std::string>& args) { return tessera::testing::runInProcess(runAccuracyCommand, args); }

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

// `fast` is a value of --precisions: the fast math tier (shading/math_tier.h)
// measured beside float, with the same coverage (compared pixels, coverage
// difference) and an error against the truth within 1 % of float's.
TEST(AccuracyCommand, FastIsAPrecisionBesideFloat) {
  TempDir dir("accuracy_fast");
  const fs::path scene = dir.path() / "s.json", csv = dir.path() / "a.csv";
  std::ofstream(scene) << kScene;
  const Result r = run({scene.string(), "--csv", csv.string(), "--threads", "1", "--repeat", "1", "--paths", "phong",
                        "--models", "blinn", "--tessellations", "16x32", "--precisions", "float,fast"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> rows = lines(csv);
  ASSERT_EQ(rows.size(), 3u);
  auto field = [](const std::string& row, int index) {
    std::size_t begin = 0;
    for (int i = 0; i < index; ++i) begin = row.find(',', begin) + 1;
    return row.substr(begin, row.find(',', begin) - begin);
  };
  // Columns: 10 precision, 13 compared_pixels, 14 rmse, 19 coverage_diff, 20 nonfinite.
  EXPECT_EQ(field(rows[1], 10), "float");
  EXPECT_EQ(field(rows[2], 10), "fast");
  EXPECT_EQ(field(rows[1], 13), field(rows[2], 13));
  EXPECT_EQ(field(rows[1], 19), field(rows[2], 19));
  EXPECT_EQ(field(rows[2], 20), "0");
  const double exact = std::stod(field(rows[1], 14)), fast = std::stod(field(rows[2], 14));
  EXPECT_GT(exact, 0.0);
  EXPECT_NEAR(fast, exact, 0.01 * exact);
}

// An output naming the scene file (however spelt) or another output is a
// usage error before anything is written: the scene keeps its bytes and no
// CSV, table or heat map appears.
TEST(AccuracyCommand, AnOutputNamingTheSceneOrAnotherOutputWritesNothing) {
  TempDir dir("accuracy_conflict");
  const fs::path scene = dir.path() / "s.json";
  std::ofstream(scene) << kScene;
  const std::string s = scene.string(), dotted = (dir.path() / "." / "s.json").string(),
                    csv = (dir.path() / "a.csv").string();
  const std::vector<std::string> sweep = {"--paths", "phong", "--models", "blinn", "--precisions", "float",
                                          "--tessellations", "4x8", "--repeat", "1"};
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{s, "--csv", dotted}, "--csv (" + dotted + ") names the scene file (" + s + "), which would be overwritten"},
      {{s, "--csv", csv, "--markdown", s}, "--markdown (" + s + ") names the scene file"},
      {{s, "--csv", csv, "--heat-map", "phong,blinn,4x8,float=" + s}, "--heat-map (" + s + ") names the scene file"},
      {{s, "--csv", csv, "--markdown", csv}, "--csv (" + csv + ") and --markdown (" + csv + ") name the same file"},
  };
  for (auto [args, message] : cases) {
    args.insert(args.end(), sweep.begin(), sweep.end());
    const Result r = run(args);
    EXPECT_EQ(r.status, 2) << message;
    EXPECT_TRUE(r.err.starts_with("tessera: ")) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  EXPECT_EQ(readWholeFile(scene), kScene);
  EXPECT_EQ(dir.entryCount(), 1u);
}

// Every output is staged: when a write fails (EFBIG under an 800-byte
// file-size limit, as ENOSPC on a full disk) the previous file stays as it
// was and no temporary is left. The CSV is replaced whole after each row, so
// the rows measured before the failure are kept; the heat map and the table
// are replaced only at the end. (The limit is above what the progress bar
// and the message write to stderr, which is a file in the child's directory.)
TEST(AccuracyCommand, AFailingWriteKeepsThePreviousFiles) {
  TempDir dir("accuracy_fsize");
  std::ofstream(dir / "s.json") << kScene;
  constexpr rlim_t kLimit = 800;
  auto sweep = [](const std::string& paths, std::vector<std::string> extra, const std::string& tessellation = "4x8") {
    std::vector<std::string> args = {"accuracy", "s.json", "--csv", "a.csv", "--paths", paths, "--models", "blinn",
                                     "--tessellations", tessellation, "--repeat", "1", "--threads", "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  const std::string all = "flat_constant,flat,gouraud,phong";
  ASSERT_EQ(tessera::testing::runCli(dir, sweep(all, {})).exitCode, 0);
  const std::string eightRows = readWholeFile(dir / "a.csv");
  ASSERT_EQ(lines(dir / "a.csv").size(), 9u);
  ASSERT_GT(eightRows.size(), kLimit);
  // A new case: the CSV with its row is over the limit, so its write fails.
  tessera::testing::CliResult r =
      tessera::testing::runCliWithFileSizeLimit(dir, sweep("phong", {}, "8x16"), kLimit);
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("a.csv: write failed"), std::string::npos) << r.err;
  EXPECT_EQ(readWholeFile(dir / "a.csv"), eightRows);
  // The measured cases again (the CSV is not rewritten), with a heat map or a
  // table over the limit: each keeps its previous contents.
  std::ofstream(dir / "h.f32") << "previous heat map";
  std::ofstream(dir / "a.md") << "previous table";
  for (const std::vector<std::string>& extra : std::vector<std::vector<std::string>>{
           {"--heat-map", "phong,blinn,4x8,float=h.f32"}, {"--markdown", "a.md"}}) {
    r = tessera::testing::runCliWithFileSizeLimit(dir, sweep(all, extra), kLimit);
    EXPECT_EQ(r.exitCode, 1) << extra[0] << ": " << r.err;
    EXPECT_NE(r.err.find(extra[0] == "--markdown" ? "a.md: write failed" : "h.f32: write failed"), std::string::npos)
        << r.err;
  }
  EXPECT_EQ(readWholeFile(dir / "a.csv"), eightRows);
  EXPECT_EQ(readWholeFile(dir / "h.f32"), "previous heat map");
  EXPECT_EQ(readWholeFile(dir / "a.md"), "previous table");
  EXPECT_EQ(dir.entryCount(), 4u);  // s.json, a.csv, h.f32, a.md: no temporary
  // The limit is what fails: without it the same command replaces both.
  r = tessera::testing::runCliWithFileSizeLimit(
      dir, sweep(all, {"--heat-map", "phong,blinn,4x8,float=h.f32", "--markdown", "a.md"}), RLIM_INFINITY);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(fs::file_size(dir / "h.f32"), std::string("48 36\n").size() + 48u * 36u * 4u);
  EXPECT_EQ(lines(dir / "a.md").size(), 10u);
  EXPECT_GT(fs::file_size(dir / "a.md"), kLimit);
  EXPECT_EQ(readWholeFile(dir / "a.csv"), eightRows);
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
                                           tessera::testing::messageOf([](const std::vector<std::string>& args) {
                                             return parseAccuracyArguments(args);
                                           }));
}

}  // namespace
}  // namespace tessera::reference
