// Every reference scene (scenes/*.json, bench/scenes/*.json) at 192x144,
// drawn by Tessera in-process and by each runner of runners/ (tessera-gl:
// OpenGL on headless EGL; tessera-vk: Vulkan; they share one command line) as
// a child process, which runs `tessera glsl` itself and writes float RGBA and
// primitive-ID EXRs. glsl::crossCheck compares them as
// tests/glsl/llvmpipe_cross_check_test.cpp does for OSMesa: over the pixels
// covered in both the colours agree to at least 60 dB PSNR; a pixel covered
// in one image only, or by different triangles in the two, has its centre
// within 1/256 pixel (one sub-pixel step) of an edge of a triangle that
// covers it. A runner that cannot open a device (exit status 3) is skipped.
//
// The runners come from tests/runners/CMakeLists.txt as TESSERA_RUNNERS, their
// paths separated by '|'.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "glsl/cross_check.h"
#include "image/image_io.h"
#include "raster/framebuffer.h"
#include "raster/renderer.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"
#include "tests/support/temp_dir.h"

#ifndef TESSERA_RUNNERS
#error "runner_cross_check_test.cpp needs TESSERA_RUNNERS, the runners' paths separated by '|'"
#endif

extern char** environ;

namespace tessera {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 192, kHeight = 144;
constexpr double kEdgeTolerance = 1.0 / 256.0;
constexpr double kMinPsnr = 60.0;

std::vector<std::string> runners() {
  std::vector<std::string> paths;
  const std::string all = TESSERA_RUNNERS;
  for (std::size_t start = 0; start <= all.size();) {
    const std::size_t end = std::min(all.find('|', start), all.size());
    if (end > start) paths.push_back(all.substr(start, end - start));
    start = end + 1;
  }
  return paths;
}

// Scene paths relative to the source tree, sorted.
std::vector<std::string> referenceScenes() {
  std::vector<std::string> names;
  for (const char* dir : {"scenes", "bench/scenes"}) {
    for (const auto& entry : fs::directory_iterator(fs::path(TESSERA_SOURCE_DIR) / dir)) {
      if (entry.path().extension() == ".json") names.push_back(std::string(dir) + "/" + entry.path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

struct ProcessResult {
  int exitCode = -1;
  std::string output;  // stdout and stderr together
};

// Runs argv[0] with `args` (no shell), output to `dir`/runner.log.
ProcessResult runProcess(const std::vector<std::string>& args, const testing::TempDir& dir) {
  std::vector<std::string> strings = args;
  std::vector<char*> argv;
  for (std::string& s : strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  const std::string log = (dir / "runner.log").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  ProcessResult result;
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    result.output = "posix_spawn failed: " + std::to_string(rc);
    return result;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.output = testing::readWholeFile(log);
  return result;
}

// "tessera-gl" -> "gl": the runner's part of the test name.
std::string runnerName(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  if (name.rfind("tessera-", 0) == 0) name = name.substr(8);
  return name;
}

using Param = std::tuple<std::string, std::string>;  // runner path, scene (relative to the source tree)

class RunnerCrossCheck : public ::testing::TestWithParam<Param> {};

TEST_P(RunnerCrossCheck, MatchesTessera) {
  const auto& [runner, sceneName] = GetParam();
  // A runner found without a device once is not started again for every scene.
  static std::map<std::string, std::string> noDevice;
  if (const auto it = noDevice.find(runner); it != noDevice.end()) GTEST_SKIP() << it->second;

  const fs::path file = fs::path(TESSERA_SOURCE_DIR) / sceneName;
  scenes::Scene scene;
  try {
    scene = scenes::loadSceneFile(file);
  } catch (const scenes::InputError& e) {
    const std::string what = e.what();
    if (e.field.ends_with(".mesh") && what.ends_with("not found")) GTEST_SKIP() << "mesh missing: " << what;
    FAIL() << what;
  }
  scenes::setImageSize(scene, kWidth, kHeight);
  raster::Renderer renderer({.threads = 2});
  raster::Framebuffer fb(kWidth, kHeight, raster::PrimitiveIdPlane::Yes);
  scenes::renderScene(scene, renderer, fb);

  // The runner: its own `tessera glsl` (TESSERA names the one built here).
  std::string dirName = runnerName(runner) + "_" + fs::path(sceneName).stem().string();
  testing::TempDir dir("runner_" + dirName);
  ::setenv("TESSERA", TESSERA_CLI, 1);
  const ProcessResult run = runProcess({runner, file.string(), "-o", (dir / "color.exr").string(), "--primitive-ids",
                                        (dir / "ids.exr").string(), "--size",
                                        std::to_string(kWidth) + "x" + std::to_string(kHeight)},
                                       dir);
  if (run.exitCode == 3) {
    noDevice[runner] = runner + ": no device: " + run.output;
    GTEST_SKIP() << noDevice[runner];
  }
  ASSERT_EQ(run.exitCode, 0) << runner << " failed:\n" << run.output;
  const image::Image color = image::readImage(dir / "color.exr");
  const image::PrimitiveIdImage ids = image::readPrimitiveIds(dir / "ids.exr");
  ASSERT_EQ(color.width, kWidth);
  ASSERT_EQ(color.height, kHeight);
  ASSERT_EQ(color.channels, 4);
  ASSERT_EQ(ids.width, kWidth);
  ASSERT_EQ(ids.height, kHeight);

  const glsl::CrossCheck check =
      glsl::crossCheck(scene, glsl::interleave(fb.colors()), fb.primitiveIds(), color.pixels, ids.ids, kEdgeTolerance);
  const compare::IdCompareResult& idc = check.ids;
  RecordProperty("psnr", std::to_string(check.color.overall.psnr));
  RecordProperty("ids_only_tessera", std::to_string(idc.onlyA.count));
  RecordProperty("ids_only_runner", std::to_string(idc.onlyB.count));
  RecordProperty("ids_different", std::to_string(idc.different.count));
  std::printf("%-4s %-38s PSNR %7.2f dB  max abs %.6f  covered %zu/%zu  only-tessera %zu only-%s %zu  different %zu "
              "(near edge %zu)  max edge distance of coverage differences %.5f px\n",
              runnerName(runner).c_str(), sceneName.c_str(), check.color.overall.psnr, check.color.overall.maxAbs,
              idc.coveredA, idc.coveredB, idc.onlyA.count, runnerName(runner).c_str(), idc.onlyB.count,
              idc.different.count, check.differentNearEdge, check.maxCoverageEdgeDistance);
  EXPECT_GT(idc.sameTriangle, std::size_t(kWidth * kHeight / 50)) << "the scene should cover part of the image";
  EXPECT_GE(check.color.overall.psnr, kMinPsnr) << "worst pixel (" << check.color.overall.worstX << ", "
                                                << check.color.overall.worstY << ")";
  EXPECT_EQ(check.coverageFar, 0u) << check.coverageChecked << " coverage differences checked, farthest "
                                   << check.maxCoverageEdgeDistance << " px from an edge";
  EXPECT_EQ(check.coverageChecked, idc.onlyA.count + idc.onlyB.count) << "every coverage difference is checked";
  EXPECT_EQ(check.differentFar, 0u) << "pixels covered by different triangles away from any edge (of "
                                    << idc.different.count << " different)";
}

INSTANTIATE_TEST_SUITE_P(ReferenceScenes, RunnerCrossCheck,
                         ::testing::Combine(::testing::ValuesIn(runners()), ::testing::ValuesIn(referenceScenes())),
                         [](const ::testing::TestParamInfo<Param>& info) {
                           std::string name = runnerName(std::get<0>(info.param)) + "_" +
                                              fs::path(std::get<1>(info.param)).parent_path().string() + "_" +
                                              fs::path(std::get<1>(info.param)).stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace tessera
