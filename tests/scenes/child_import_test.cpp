// child_import_test.cpp — importInChild with import functions that crash,
// hang, run out of memory or throw, each giving a ChildImportError that says
// which (never ending this process); a mesh coming back through the pipe
// unchanged; and loadMesh on the assimp findings of the mesh fuzzer
// (fuzz/findings/: hangs, an over-read, a leak), each an InputError naming
// the file within its time limit instead of a hang or a signal.
#include "scenes/child_import.h"

#include <csignal>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "scenes/mesh_loader.h"
#include "scenes/scene.h"

#include "tests/support/temp_dir.h"

namespace tessera::scenes {
namespace {

namespace fs = std::filesystem;

std::string childError(const std::function<shading::Mesh()>& import, ChildLimits limits = {}) {
  try {
    importInChild(import, limits, "prefix: ");
  } catch (const ChildImportError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ChildImport, MeshComesBackUnchanged) {
  shading::Mesh sent;
  for (int i = 0; i < 100000; ++i) {  // 2.4 MB of arrays: more than a pipe buffer
    sent.positions.push_back({float(i), -float(i) * 0.5f, 1e-30f * float(i)});
    sent.normals.push_back({0.0f, float(i % 7), 1.0f});
    sent.indices.push_back(std::uint32_t(i * 3 + 1));
  }
  const shading::Mesh got = importInChild([&] { return sent; }, ChildLimits{}, "");
  EXPECT_EQ(got.positions, sent.positions);
  EXPECT_EQ(got.normals, sent.normals);
  EXPECT_EQ(got.indices, sent.indices);
}

TEST(ChildImport, EmptyNormalsStayEmpty) {
  shading::Mesh sent;
  sent.positions = {{1, 2, 3}};
  sent.indices = {0, 0, 0};
  const shading::Mesh got = importInChild([&] { return sent; }, ChildLimits{}, "");
  EXPECT_EQ(got.positions, sent.positions);
  EXPECT_TRUE(got.normals.empty());
  EXPECT_EQ(got.indices, sent.indices);
}

TEST(ChildImport, ACrashIsReportedWithItsSignal) {
  const std::string kill = childError([]() -> shading::Mesh {
    std::raise(SIGKILL);
    return {};
  });
  EXPECT_EQ(kill, "the importer crashed on this file (signal 9, SIGKILL)");
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  // (The sanitizers catch SIGSEGV themselves, report, and exit with status 1.)
  const std::string segv = childError([]() -> shading::Mesh {
    std::raise(SIGSEGV);
    return {};
  });
  EXPECT_EQ(segv, "the importer crashed on this file (signal 11, SIGSEGV)");
#endif
}

TEST(ChildImport, AHangIsStoppedAtTheTimeLimit) {
  const auto start = std::chrono::steady_clock::now();
  ChildLimits limits;
  limits.seconds = 0.5;
  const std::string message = childError(
      []() -> shading::Mesh {
        for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
      },
      limits);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(message, "the importer did not finish within 0.5 s and was stopped (assimp loops on some malformed files)");
  EXPECT_LT(seconds, 30.0);  // not a timing assertion: only that the child did not run on
}

TEST(ChildImport, ErrorsAndOutOfMemoryComeBackAsMessages) {
  EXPECT_EQ(childError([]() -> shading::Mesh { throw std::runtime_error("prefix: mesh file 'x': no triangles"); }),
            "mesh file 'x': no triangles");
  EXPECT_EQ(childError([]() -> shading::Mesh { throw std::runtime_error("other: kept whole"); }), "other: kept whole");
  EXPECT_EQ(childError([]() -> shading::Mesh { throw std::bad_alloc(); }), "out of memory while loading it");
  EXPECT_EQ(childError([]() -> shading::Mesh { std::_Exit(0); }),
            "the importer failed on this file (exit status 0, no mesh sent back)");
}

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
TEST(ChildImport, TheMemoryLimitStopsARunawayAllocation) {
  ChildLimits limits;
  limits.memoryBytes = std::uint64_t(64) << 20;
  const std::string message = childError(
      []() -> shading::Mesh {
        std::vector<char> big(std::size_t(1) << 30, 1);  // 1 GiB against a 64 MiB limit
        shading::Mesh m;
        m.indices.push_back(std::uint32_t(big[12345]));
        return m;
      },
      limits);
  EXPECT_EQ(message, "out of memory while loading it");
}
#endif

// The mesh fuzzer's findings: a first line naming the format (the file
// extension assimp picks its importer by), then the file's bytes.
TEST(ChildImport, AssimpFindingsGiveAnErrorNamingTheFile) {
  tessera::testing::TempDir dir("child_import_findings");
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(TESSERA_SOURCE_DIR) / "fuzz" / "findings")) {
    if (entry.path().extension() != ".mesh") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::string hint;
    std::getline(in, hint);
    std::stringstream body;
    body << in.rdbuf();
    const fs::path file = dir / (entry.path().stem().string() + "." + hint);
    std::ofstream(file, std::ios::binary) << body.str();
    MeshImportOptions options;
    options.seconds = 3;  // the hangs run for minutes; a valid file this small imports in milliseconds
    const auto start = std::chrono::steady_clock::now();
    try {
      const shading::Mesh mesh = loadMesh(file, "scene.json", "objects[0].mesh", options);
      // The over-read and the leak need a sanitizer to be seen; without one
      // such a file may load. Then it is a valid mesh.
      EXPECT_FALSE(mesh.indices.empty()) << file;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("scene.json: objects[0].mesh: mesh file '" + file.string() + "': ", 0), 0u) << message;
      if (entry.path().stem().string().ends_with("-hang")) {
        EXPECT_NE(message.find("did not finish within 3 s"), std::string::npos) << message;
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 60.0) << file;  // bounded, not timed: the hangs ran for minutes before
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

}  // namespace
}  // namespace tessera::scenes
