// runner.h — what every runner shares: its errors and exit statuses, its
// command line, and main's steps (list devices, or export, draw, write).
//
// A runner (tessera-gl, tessera-vk) fills in a Runner: its name, which
// shaders of the export it compiles, its help texts, and two functions, one
// listing its devices, one drawing an Export into a Frame. runnerMain does
// the rest, the same way for every runner.
//
// Does not: include a Tessera header or link a Tessera library. The runners
// depend on the export format only (glsl/README.md).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace runner {

struct Export;
struct Frame;

// Exit status 1: an error; the message names the file and the field (or the
// API call) where it happened.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Exit status 2: the command line is wrong.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Exit status 3: no device (no driver, no context, no suitable GPU). Tests
// skip a runner that exits with 3.
struct NoDevice : std::runtime_error {
  using std::runtime_error::runtime_error;
};
[[noreturn]] void fail(const std::string& message);  // throws Error

// The command line every runner takes:
//   NAME SCENE.json|EXPORT_DIR -o OUT [--depth F] [--primitive-ids F]
//        [--device N] [--list-devices] [--size WxH] [runner flags]
struct Options {
  std::string input;              // a scene .json, or a directory written by `tessera glsl`
  std::string color, depth, ids;  // -o, --depth, --primitive-ids ("" = not written)
  std::string size;               // --size WxH, checked: positive integers
  std::optional<std::uint32_t> device;  // --device N (nullopt: the runner's default)
  bool listDevices = false;
  bool help = false;
  std::vector<std::string> flags;  // the runner's own flags given (Runner::flags)
  bool has(const std::string& flag) const;
};

// A flag without a value that only one runner knows, e.g. --no-clip-control.
struct Flag {
  const char* name;
  const char* help;  // one line of --help
};

struct Runner {
  const char* name;      // "tessera-gl": messages, --help, temporary directory names
  const char* glsl;      // the export's shaders it compiles: "330" or "450"
  const char* summary;   // --help: what it draws with, one or two lines ending in '\n'
  const char* device;    // --help: what --device N picks
  const char* list;      // --help: what --list-devices prints
  const char* noDevice;  // --help: when it exits with status 3
  std::vector<Flag> flags;
  void (*listDevices)();                                // --list-devices: print to stdout
  Frame (*draw)(const Options& options, const Export& x);  // rows top to bottom
};

// Parses the command line; UsageError when it is wrong (output extensions
// included: .png/.exr/.tif/.tiff for colour, .exr/.tif/.tiff for depth and IDs).
Options parseArguments(int argc, char** argv, const Runner& runner);
std::string usage(const Runner& runner);

// main: parse; --help or --list-devices; else the export (openExport), the
// draw, the files (writeImages). Returns the exit status, messages on stderr
// as "NAME: ...".
int runnerMain(int argc, char** argv, const Runner& runner);

// "--device N: there are C device(s) (see --list-devices)": exit status 1.
[[noreturn]] void noSuchDevice(std::uint32_t index, std::size_t count);

}  // namespace runner
