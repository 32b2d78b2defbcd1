// cli/command_line.h on a made-up command `tessera paint [FILE] -o OUT
// [--size S] [--pair A B] [--fast]`: what parses, and the message of every
// kind of mistake (each names the option or argument at fault).
#include "cli/command_line.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace tessera::cli {
namespace {

struct Paint {
  std::optional<std::string> file, output, size;
  std::pair<std::string, std::string> pair;
  bool pairGiven = false;
  bool fast = false;
};

Paint parsePaint(const std::vector<std::string>& args) {
  const std::unique_ptr<CLI::App> app = makeApp("paint");
  Paint p;
  addValue(*app, "file", p.file, "FILE", "the input");
  addValue(*app, "-o,--output", p.output, "OUT", "the output");
  addValue(*app, "--size", p.size, "S", "the size");
  const CLI::Option* pair = app->add_option("--pair", p.pair, "two things");
  addFlag(*app, "--fast", p.fast, "go fast");
  parse(*app, args);
  p.pairGiven = pair->count() > 0;
  return p;
}

std::string message(const std::vector<std::string>& args) {
  try {
    parsePaint(args);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(CommandLine, EverySpellingOfAValue) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"-o", "x.png"}, {"-ox.png"}, {"--output", "x.png"}, {"--output=x.png"}}) {
    EXPECT_EQ(parsePaint(args).output, "x.png") << args[0];
  }
  const Paint p = parsePaint({"in.json", "--size", "-", "--pair", "a", "b", "--fast"});
  EXPECT_EQ(p.file, "in.json");
  EXPECT_EQ(p.size, "-");  // a lone "-" is a value (stdout, by convention), not an option
  EXPECT_TRUE(p.pairGiven);
  EXPECT_EQ(p.pair, (std::pair<std::string, std::string>{"a", "b"}));
  EXPECT_TRUE(p.fast);
  const Paint none = parsePaint({});
  EXPECT_FALSE(none.file);
  EXPECT_FALSE(none.output);
  EXPECT_FALSE(none.fast);
  EXPECT_FALSE(none.pairGiven);
  // "--" ends the options: what follows is positional.
  EXPECT_EQ(parsePaint({"--", "-file-"}).file, "-file-");
}

TEST(CommandLine, APairTakesExactlyTwoValues) {
  const Paint p = parsePaint({"--pair", "a", "b", "in.json"});
  EXPECT_EQ(p.pair.second, "b");
  EXPECT_EQ(p.file, "in.json");
  EXPECT_EQ(message({"--pair", "a"}), "--pair needs 2 values (see tessera paint --help)");
}

TEST(CommandLine, EveryMistakeNamesTheOptionOrArgument) {
  EXPECT_EQ(message({"-o", "a", "--output", "b"}), "-o/--output is given more than once");
  EXPECT_EQ(message({"--size", "1", "--size=1"}), "--size is given more than once");
  EXPECT_EQ(message({"--fast", "--fast"}), "--fast is given more than once");
  EXPECT_EQ(message({"--pair", "a", "b", "--pair", "c", "d"}), "--pair is given more than once");
  EXPECT_EQ(message({"--size"}), "--size needs a value (see tessera paint --help)");
  EXPECT_EQ(message({"-o"}), "-o/--output needs a value (see tessera paint --help)");
  EXPECT_EQ(message({"--fast=1"}), "--fast takes no value (see tessera paint --help)");
  EXPECT_EQ(message({"--slow"}), "unknown option '--slow' (see tessera paint --help)");
  EXPECT_EQ(message({"-x"}), "unknown option '-x' (see tessera paint --help)");
  EXPECT_EQ(message({"a.json", "b.json"}), "unexpected argument 'b.json' (see tessera paint --help)");
  // CLI11 has no -h/--help here: the command adds its own when it wants one.
  EXPECT_EQ(message({"--help"}), "unknown option '--help' (see tessera paint --help)");
}

}  // namespace
}  // namespace tessera::cli
