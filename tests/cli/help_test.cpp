// cli/help.h on a made-up command `tessera paint`: the help is generated from
// the declared options, so every declared option (and no hidden one) appears
// with its value name and description, in declaration order, and the usage
// line is built from the positionals and the options marked required. The
// expected texts are written out by hand here.
#include "cli/help.h"

#include <optional>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "cli/command_line.h"

namespace tessera::cli {
namespace {

struct Paint {
  std::optional<std::string> file, output, size, secret;
  std::pair<std::string, std::string> pair;
  bool fast = false, help = false;
};

std::unique_ptr<CLI::App> paintApp(Paint& p) {
  auto app = makeApp("paint", "Paints FILE.", "Exit status: 0.");
  addValue(*app, "file", p.file, "FILE", "the input");
  required(addValue(*app, "-o,--output", p.output, "OUT", "the output,\nPNG or EXR"));
  addValue(*app, "--size", p.size, "WxH", "the size");
  app->add_option("--pair", p.pair, "two things")->type_name("A B");
  addFlag(*app, "--fast", p.fast, "go fast");
  addValue(*app, "--secret", p.secret, "X", "not shown")->group("");
  addFlag(*app, "-h,--help", p.help, "show this help");
  return app;
}

TEST(Help, IsGeneratedFromTheDeclaredOptions) {
  Paint p;
  const std::string help = paintApp(p)->help();
  EXPECT_EQ(help,
            "usage: tessera paint [FILE] -o OUT [options]\n"
            "\n"
            "Paints FILE.\n"
            "\n"
            "  FILE                   the input\n"
            "  -o, --output OUT       the output,\n"
            "                         PNG or EXR\n"
            "  --size WxH             the size\n"
            "  --pair A B             two things\n"
            "  --fast                 go fast\n"
            "  -h, --help             show this help\n"
            "\n"
            "Exit status: 0.\n");
}

TEST(Help, UsageLineShowsRequiredPositionalsWithoutBrackets) {
  std::optional<std::string> scene, csv, size;
  auto app = makeApp("sweep");
  required(addValue(*app, "scene", scene, "SCENE.json", "the scene"));
  required(addValue(*app, "--csv", csv, "OUT.csv", "the table"));
  EXPECT_EQ(usageLine(*app), "tessera sweep SCENE.json --csv OUT.csv");
  addValue(*app, "--size", size, "WxH", "the size");
  EXPECT_EQ(usageLine(*app), "tessera sweep SCENE.json --csv OUT.csv [options]");
  // Marking an option required changes only the help: the command checks it.
  parse(*app, {});
  EXPECT_FALSE(csv);
}

TEST(Help, ALongNameMovesTheDescriptionToTheNextLine) {
  std::optional<std::string> v;
  auto app = makeApp("x");
  addValue(*app, "--a-very-long-option-name", v, "VALUE", "what it is");
  EXPECT_EQ(app->help(),
            "usage: tessera x [options]\n"
            "\n"
            "  --a-very-long-option-name VALUE\n"
            "                         what it is\n");
}

}  // namespace
}  // namespace tessera::cli
