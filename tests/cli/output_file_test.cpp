// StagedFile's temporary-then-rename protocol and findPathConflict's notion
// of "the same file", in-process (the CLI's use of both is in cli_test.cpp).
#include "cli/output_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace tessera::cli {
namespace {

namespace fs = std::filesystem;

using tessera::testing::TempDir;

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeFile(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

TEST(StagedFile, DestinationChangesOnlyAtCommit) {
  TempDir dir("staged_commit");
  const fs::path file = dir / "out.json";
  writeFile(file, "old");
  StagedFile staged(file);
  EXPECT_EQ(staged.temporary().parent_path(), file.parent_path());
  EXPECT_EQ(staged.temporary().extension(), ".json");
  staged.write(std::string_view("new"));
  EXPECT_EQ(readFile(file), "old");
  EXPECT_EQ(readFile(staged.temporary()), "new");
  staged.commit();
  EXPECT_EQ(readFile(file), "new");
  EXPECT_EQ(dir.entryCount(), 1u);
}

TEST(StagedFile, DroppedWithoutCommitLeavesDestinationAndNoTemporary) {
  TempDir dir("staged_dropped");
  const fs::path file = dir / "out.json";
  writeFile(file, "old");
  {
    StagedFile staged(file);
    staged.write(std::string_view("new"));
  }
  EXPECT_EQ(readFile(file), "old");
  EXPECT_EQ(dir.entryCount(), 1u);
}

TEST(StagedFile, MissingDirectoryOrDirectoryDestinationThrowsNamingIt) {
  TempDir dir("staged_bad_destination");
  fs::create_directory(dir / "d");
  for (const fs::path& bad : {dir / "no_dir" / "x.json", dir / "d"}) {
    try {
      StagedFile staged(bad);
      FAIL() << bad;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(dir.entryCount(), 1u);
}

TEST(PathConflict, SameFileHoweverSpelt) {
  TempDir dir("path_conflict");
  writeFile(dir / "scene.json", "{}");
  fs::create_directory(dir / "sub");
  fs::create_symlink("scene.json", dir / "link.json");
  fs::create_hard_link(dir / "scene.json", dir / "hard.json");
  fs::create_directory_symlink("sub", dir / "sublink");
  const std::vector<PathRole> inputs = {{"the scene file", dir / "scene.json"}};
  for (const fs::path& same : {dir / "scene.json", dir / "sub" / ".." / "scene.json", dir / "link.json",
                               dir / "hard.json", dir / "." / "scene.json"}) {
    const std::vector<PathRole> outputs = {{"-o", dir / "out.png"}, {"--stats", same}};
    const auto conflict = findPathConflict(outputs, inputs);
    ASSERT_TRUE(conflict.has_value()) << same;
    EXPECT_NE(conflict->find("--stats"), std::string::npos) << *conflict;
    EXPECT_NE(conflict->find("the scene file"), std::string::npos) << *conflict;
  }
  // Two outputs that do not exist yet, spelt differently (one through a symlinked directory).
  for (const fs::path& same : {dir / "sub" / "out.png", dir / "sublink" / "out.png", dir / "sub" / "." / "out.png"}) {
    const std::vector<PathRole> outputs = {{"-o", dir / "sub" / "out.png"}, {"--primitive-ids", same}};
    EXPECT_TRUE(findPathConflict(outputs, inputs).has_value()) << same;
  }
  const std::vector<PathRole> distinct = {{"-o", dir / "out.png"}, {"--primitive-ids", dir / "ids.tif"},
                                          {"--stats", dir / "sub" / "scene.json"}};
  EXPECT_FALSE(findPathConflict(distinct, inputs).has_value());
}

}  // namespace
}  // namespace tessera::cli
