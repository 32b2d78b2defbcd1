// runner.cpp — the runners' shared command line and main (runner.h).
//
// Does not: touch a graphics API; the Runner's functions do.
#include "runner.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "export.h"
#include "image_files.h"

namespace runner {

namespace fs = std::filesystem;

void fail(const std::string& message) { throw Error(message); }

bool Options::has(const std::string& flag) const { return std::find(flags.begin(), flags.end(), flag) != flags.end(); }

void noSuchDevice(std::uint32_t index, std::size_t count) {
  fail("--device " + std::to_string(index) + ": there are " + std::to_string(count) + " device(s) (see --list-devices)");
}

std::string usage(const Runner& r) {
  std::string text = std::string("usage: ") + r.name + " SCENE.json|EXPORT_DIR -o OUT [options]\n" + r.summary +
      "Writes what `tessera render` writes (a SCENE.json is first exported by `tessera glsl`\n"
      "into a temporary directory):\n"
      "  -o, --output OUT     colour: .png (RGBA 8-bit linear, round(clamp(c) * 255)),\n"
      "                       .exr, .tif or .tiff (RGBA float, clamped to [0, 1])\n"
      "  --depth F            window depth: .exr (one FLOAT channel Z), .tif or .tiff\n"
      "  --primitive-ids F    primitive IDs: .exr (one UINT channel id, 4294967295: none),\n"
      "                       .tif or .tiff\n"
      "  --size WxH           image size, passed on to `tessera glsl` (an export must have it)\n"
      "  --device N           " + r.device + "\n"
      "  --list-devices       " + r.list + "\n";
  for (const Flag& f : r.flags) {
    std::string name = f.name;
    name.resize(std::max<std::size_t>(name.size() + 1, 21), ' ');
    text += "  " + name + f.help + "\n";
  }
  text += std::string("The tessera executable: $TESSERA, else the one beside ") + r.name + ".\n" +
          "Exit status: 0 success, 1 error, 2 usage error, 3 no device (" + r.noDevice + ").\n";
  return text;
}

namespace {

std::string lowerExtension(const std::string& file) {
  std::string e = fs::path(file).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// Refused before anything is drawn, with the formats that can hold the data.
void checkOutputs(const Options& o) {
  const std::string c = lowerExtension(o.color);
  if (c != ".png" && c != ".exr" && c != ".tif" && c != ".tiff") {
    throw UsageError(o.color + ": unsupported colour extension (use .png, .exr, .tif or .tiff)");
  }
  if (o.color == o.depth || o.color == o.ids || (!o.depth.empty() && o.depth == o.ids)) {
    throw UsageError("the same file named for two outputs");
  }
  for (const std::string* f : {&o.depth, &o.ids}) {
    const std::string e = lowerExtension(*f);
    if (!f->empty() && e != ".exr" && e != ".tif" && e != ".tiff") {
      throw UsageError(*f + ": unsupported extension (use .exr, .tif or .tiff: 32-bit channels)");
    }
  }
}

}  // namespace

Options parseArguments(int argc, char** argv, const Runner& runner) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(a + " needs a value");
      return argv[++i];
    };
    const bool runnerFlag = std::any_of(runner.flags.begin(), runner.flags.end(), [&](const Flag& f) { return a == f.name; });
    if (a == "-h" || a == "--help") {
      o.help = true;
      return o;
    } else if (a == "-o" || a == "--output") {
      o.color = value();
    } else if (a == "--depth") {
      o.depth = value();
    } else if (a == "--primitive-ids") {
      o.ids = value();
    } else if (a == "--size") {
      o.size = value();
      unsigned w = 0, h = 0;
      char x = 0, extra = 0;
      if (std::sscanf(o.size.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || x != 'x' || w == 0 || h == 0) {
        throw UsageError("--size: expected WxH with positive integers, got '" + o.size + "'");
      }
    } else if (a == "--device") {
      const std::string v = value();
      char* end = nullptr;
      const unsigned long n = std::strtoul(v.c_str(), &end, 10);
      if (v.empty() || *end || v[0] == '-' || n > UINT32_MAX) throw UsageError("--device: expected an index, got '" + v + "'");
      o.device = std::uint32_t(n);
    } else if (a == "--list-devices") {
      o.listDevices = true;
    } else if (runnerFlag) {
      o.flags.push_back(a);
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option " + a);
    } else if (o.input.empty()) {
      o.input = a;
    } else {
      throw UsageError("more than one input: '" + o.input + "' and '" + a + "'");
    }
  }
  if (o.listDevices) return o;
  if (o.input.empty()) throw UsageError("no input (a scene .json or an export directory)");
  if (o.color.empty()) throw UsageError("no output: -o OUT is required");
  checkOutputs(o);
  return o;
}

int runnerMain(int argc, char** argv, const Runner& runner) {
  try {
    const Options o = parseArguments(argc, argv, runner);
    if (o.help) {
      std::fputs(usage(runner).c_str(), stdout);
      return 0;
    }
    if (o.listDevices) {
      runner.listDevices();
      return 0;
    }
    const Export x = openExport(o, runner);
    Frame frame = runner.draw(o, x);
    writeImages(o, frame);
    std::fprintf(stderr, "%s: %s: %ux%u, %zu program(s)\n", runner.name, o.color.c_str(), x.width, x.height,
                 x.programs.size());
    return 0;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s (%s --help for usage)\n", runner.name, e.what(), runner.name);
    return 2;
  } catch (const NoDevice& e) {
    std::fprintf(stderr, "%s: no device: %s\n", runner.name, e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", runner.name, e.what());
    return 1;
  }
}

}  // namespace runner
