// The `tessera` binary end to end (TESSERA_CLI, run as a child process): the
// top-level commands, one usage error, and what only a process can show — a
// file-size limit (a full disk), inputs that would block, the TESSERA_ISA
// environment variable, an emulated CPU. Everything else about `tessera
// render` runs in-process in render_command_test.cpp.
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "app/render_command.h"

#include "tests/scenes/quad_scene.h"
#include "tests/support/cli_process.h"
#include "tests/support/temp_dir.h"

namespace tessera::app {
namespace {

using namespace scenes;
using namespace image;

namespace fs = std::filesystem;
using namespace scenes::quad_scene;
using tessera::testing::CliResult;
using tessera::testing::runCli;
using tessera::testing::runCliWithFileSizeLimit;
using tessera::testing::TempDir;

TEST(Cli, VersionPrintsVersion) {
  TempDir dir("cli_version");
  const CliResult r = runCli(dir, {"--version"});
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_TRUE(std::regex_search(r.out, std::regex("^tessera [0-9]+\\.[0-9]+\\.[0-9]+\n$"))) << r.out;
}

// `tessera --help` lists every command with the usage line that the
// command's own help (generated from its options) starts with.
TEST(Cli, HelpDescribesCommands) {
  TempDir dir("cli_help");
  const CliResult top = runCli(dir, {"--help"});
  EXPECT_EQ(top.exitCode, 0);
  EXPECT_TRUE(top.out.starts_with("usage: tessera [options] COMMAND ...\n")) << top.out;
  for (const char* command : {"render", "truth", "accuracy", "diff", "glsl", "suite"}) {
    const CliResult help = runCli(dir, {command, "--help"});
    EXPECT_EQ(help.exitCode, 0) << command;
    const std::string usage = help.out.substr(0, help.out.find('\n'));
    EXPECT_TRUE(usage.starts_with(std::string("usage: tessera ") + command + " ")) << usage;
    EXPECT_TRUE(contains(top.out, "\n  " + std::string(command) + " ")) << command;
    EXPECT_TRUE(contains(top.out, usage + "\n")) << usage;
  }
  EXPECT_EQ(runCli(dir, {"render", "--help"}).out, renderHelp());
}

TEST(Cli, NoCommandOrUnknownCommandIsUsageError) {
  TempDir dir("cli_no_command");
  const CliResult none = runCli(dir, {});
  EXPECT_EQ(none.exitCode, 2);
  EXPECT_EQ(none.err, "tessera: no command (see tessera --help)\n");
  const CliResult r = runCli(dir, {"paint"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.err, "tessera: unknown command 'paint' (see tessera --help)\n");
}

// The process's side of a usage error: exit status 2, one line on stderr
// naming the option, nothing written.
TEST(Cli, RepeatedOptionExitsTwo) {
  TempDir dir("cli_repeated");
  const CliResult r = runCli(dir, {"render", "-o", "out.png", "--threads", "2", "--threads=3"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.err, "tessera: --threads is given more than once\n");
  EXPECT_EQ(dir.entryCount(), 0u);
}

TEST(Cli, RendersTheKnownScene) {
  TempDir dir("cli_ids");
  writeQuadScene(dir);
  const CliResult r = runCli(dir, {"render", "quads.json", "-o", "out.png", "--primitive-ids", "ids.tif"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectIds(dir / "ids.tif", kWidth, kHeight, 0.0, 24.0);
  EXPECT_EQ(readImage(dir / "out.png").width, kWidth);
}

// --- Never losing data -------------------------------------------------------

// A full disk, simulated by a 4 KiB file-size limit: each format's write must
// fail with exit 1, name the file, keep the previous file and leave no
// temporary. (OpenImageIO's PNG writer ignores its write errors; the PNG is
// encoded in memory and written by Tessera, which checks them.)
TEST(Cli, FullDiskKeepsPreviousImageInEveryFormat) {
  TempDir dir("cli_full_disk");
  for (const char* name : {"out.png", "out.exr", "out.tif"}) {
    writeFile(dir / name, "previous");
    const CliResult r = runCliWithFileSizeLimit(dir, {"render", "-o", name, "--size", "256x256"}, 4096);
    EXPECT_EQ(r.exitCode, 1) << name << ": " << r.err;
    EXPECT_TRUE(contains(r.err, name)) << r.err;
    EXPECT_TRUE(sameText(dir / name, "previous")) << name;
  }
  EXPECT_EQ(dir.entryCount(), 3u);  // no temporary left behind
  // The limit is what fails: without it, the same command writes the image.
  const CliResult ok = runCliWithFileSizeLimit(dir, {"render", "-o", "out.png", "--size", "256x256"}, RLIM_INFINITY);
  EXPECT_EQ(ok.exitCode, 0) << ok.err;
  EXPECT_EQ(readImage(dir / "out.png").width, 256);
}

// A write that fails part-way: under a 16 KiB file-size limit the image
// (one flat colour, under 1 KiB as PNG) is staged, then the primitive IDs
// (a different triangle at nearly every pixel, about 75 KiB) fail. The
// staged image must not replace out.png.
TEST(Cli, OutputFailingPartWayReplacesNoOtherOutput) {
  TempDir dir("cli_all_or_nothing");
  writeFile(dir / "out.png", "previous image");
  writeFile(dir / "ids.tif", "previous ids");
  writeFile(dir / "flat.json", R"({
  "image": {"width": 256, "height": 256},
  "camera": {"type": "orthographic", "left": -1, "right": 1, "bottom": -1, "top": 1},
  "global_ambient": [0, 0, 0],
  "materials": {"glow": {"emission": [1, 0.5, 0], "ambient": [0, 0, 0], "diffuse": [0, 0, 0]}},
  "objects": [{"mesh": {"plane": {"size": 2, "subdivisions": 128}}, "material": "glow"}]
})");
  const CliResult r = runCliWithFileSizeLimit(
      dir, {"render", "flat.json", "-o", "out.png", "--primitive-ids", "ids.tif"}, 16384);
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "ids.tif")) << r.err;
  EXPECT_TRUE(sameText(dir / "out.png", "previous image"));
  EXPECT_TRUE(sameText(dir / "ids.tif", "previous ids"));
  EXPECT_EQ(dir.entryCount(), 3u);  // flat.json, out.png, ids.tif
}

// Inputs that are not regular files: each gets exit 1 and a message saying
// what the path is, promptly. `timeout` guards the FIFOs, whose open() would
// block forever waiting for a writer: a hang shows as exit 124.
TEST(Cli, NonRegularInputsAreRefusedNotHungOn) {
  TempDir dir("cli_non_regular");
  ASSERT_EQ(::mkfifo((dir / "fifo.json").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((dir / "fifo.obj").c_str(), 0600), 0);
  fs::create_directory(dir / "folder.json");
  fs::create_symlink("loop-b.obj", dir / "loop-a.obj");
  fs::create_symlink("loop-a.obj", dir / "loop-b.obj");
  auto sceneWithMesh = [&](const std::string& name, const std::string& mesh) {
    writeFile(dir / name, R"({"camera": {"type": "orthographic"}, "objects": [{"mesh": ")" + mesh + R"("}]})");
    return name;
  };
  struct Case {
    std::string scene, mentions;
  };
  const std::vector<Case> cases = {
      {"fifo.json", "not a regular file (a FIFO)"},
      {"/dev/zero", "not a regular file (a character device)"},
      {"folder.json", "is a directory"},
      {sceneWithMesh("fifo-mesh.json", "fifo.obj"), "objects[0].mesh: mesh file"},
      {sceneWithMesh("loop-mesh.json", "loop-a.obj"), "symlink loop"},
  };
  for (const Case& c : cases) {
    const CliResult r = runCli(dir, {"render", c.scene, "-o", "out.png"}, "timeout 60");
    EXPECT_EQ(r.exitCode, 1) << c.scene << ": " << r.err;
    EXPECT_TRUE(contains(r.err, c.mentions)) << r.err;
    EXPECT_FALSE(contains(r.err, "bad_alloc")) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

// TESSERA_ISA is the default when --isa is absent, and a wrong one is a
// usage error naming the variable.
TEST(Cli, IsaFromTheEnvironment) {
  TempDir dir("cli_isa_env");
  writeQuadScene(dir);
  const CliResult fromEnv = runCli(dir, {"render", "quads.json", "-o", "env.png", "--stats", "-"}, "env TESSERA_ISA=scalar");
  ASSERT_EQ(fromEnv.exitCode, 0) << fromEnv.err;
  EXPECT_EQ(nlohmann::json::parse(fromEnv.out).at("isa"), "scalar");
  const CliResult r = runCli(dir, {"render", "quads.json", "-o", "out.png"}, "env TESSERA_ISA=neon");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, "TESSERA_ISA")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

// One binary for every x86-64 machine: under qemu's emulation of a CPU with
// SSE4.2 and no AVX (Intel Nehalem), auto picks sse4, asking for avx2 is a
// clear error, and the image is byte for byte the native one. Skipped where
// Debian's qemu-user is not installed.
TEST(Cli, RunsOnAnSse4OnlyCpuWithTheSameBytes) {
  if (std::system("command -v qemu-x86_64 >/dev/null 2>&1") != 0) GTEST_SKIP() << "qemu-x86_64 not installed";
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // qemu-user backs the sanitizer's terabytes of shadow memory with real
  // pages: under ASan the emulated `tessera` (even `--version`) grew to
  // 23.8 GB and was OOM-killed (status 137). The Release build runs this test.
  GTEST_SKIP() << "a sanitized binary does not run under qemu-user";
#endif
  TempDir dir("cli_isa_qemu");
  writeQuadScene(dir);
  const std::string qemu = "qemu-x86_64 -cpu Nehalem";
  CliResult r = runCli(dir, {"render", "quads.json", "-o", "sse4.png", "--stats", "-"}, qemu);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("isa"), "sse4");
  r = runCli(dir, {"render", "quads.json", "-o", "x.png", "--isa", "avx2"}, qemu);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, "does not support avx2")) << r.err;
  r = runCli(dir, {"render", "quads.json", "-o", "native.png", "--isa", "scalar"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(readFile(dir / "sse4.png"), readFile(dir / "native.png"));
}

// --max-memory: the estimate before allocation, on both sides of the limit.
// The built-in scene at 1000x1000 needs far more than 100 MiB (the process
// baseline alone is 160 MiB) and far less than 4 GiB.
TEST(Cli, MaxMemoryRefusesPastTheLimitAndRendersWithin) {
  TempDir dir("cli_max_memory");
  const CliResult over = runCli(dir, {"render", "-o", "out.png", "--size", "1000x1000", "--max-memory", "100M"});
  EXPECT_EQ(over.exitCode, 1) << over.err;
  EXPECT_TRUE(contains(over.err, "(built-in scene): image: rendering 1000x1000 pixels needs about")) << over.err;
  EXPECT_TRUE(contains(over.err, "more than the memory limit of 100 MiB (--max-memory)")) << over.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));

  const CliResult within = runCli(dir, {"render", "-o", "out.png", "--size", "1000x1000", "--max-memory", "4G"});
  EXPECT_EQ(within.exitCode, 0) << within.err;
  EXPECT_TRUE(fs::exists(dir / "out.png"));

  const CliResult bad = runCli(dir, {"render", "-o", "bad.png", "--max-memory", "12Q"});
  EXPECT_EQ(bad.exitCode, 2) << bad.err;
  EXPECT_TRUE(contains(bad.err, "--max-memory: '12Q' is not a memory size")) << bad.err;
}

// The issue's "40 maximal spheres": each is 4,192,258 vertices and 8,384,512
// triangles, about 288 MiB loaded and prepared, so under --max-memory 512M
// the first fits (160 + 288 MiB) and the second is refused before it is built.
TEST(Cli, ManyMaximalSpheresAreRefusedNamingTheObjectNotBadAlloc) {
  TempDir dir("cli_max_spheres");
  std::string objects;
  for (int i = 0; i < 40; ++i) {
    objects += std::string(i ? ", " : "") + R"({"mesh": {"sphere": {"stacks": 2048, "slices": 2048}}})";
  }
  writeFile(dir / "spheres.json", R"({"camera": {"type": "orthographic"}, "objects": [)" + objects + "]}");
  const CliResult r = runCli(dir, {"render", "spheres.json", "-o", "out.png", "--max-memory", "512M"});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "spheres.json: objects[1].mesh.sphere: the shape of 4192258 vertices")) << r.err;
  EXPECT_TRUE(contains(r.err, "more than the memory limit of 512 MiB (--max-memory)")) << r.err;
  EXPECT_FALSE(contains(r.err, "bad_alloc")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

}  // namespace
}  // namespace tessera::app
