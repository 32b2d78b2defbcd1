// cli/dispatch.h with two made-up commands: what reaches a command (every
// word after its name, verbatim), what the top level answers itself (help,
// version) and its usage errors (exit 2, one line naming the word).
#include "cli/dispatch.h"

#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace tessera::cli {
namespace {

struct Outcome {
  int status = -1;
  std::string out, err;
  std::string ran;                 // the command that ran, "" if none
  std::vector<std::string> args;  // the words it got
};

Outcome run(const std::vector<std::string>& args) {
  Outcome o;
  auto command = [&o](std::string name, std::string usage, int status) {
    return Subcommand{name, "does " + name, [usage] { return "usage: " + usage + "\n\nMore.\n"; },
                      [&o, name, status](std::span<const std::string> a, std::ostream& out, std::ostream&) {
                        o.ran = name;
                        o.args.assign(a.begin(), a.end());
                        out << name << " ran\n";
                        return status;
                      }};
  };
  const std::vector<Subcommand> commands = {command("paint", "tessera paint FILE [options]", 0),
                                            command("erase", "tessera erase [options]", 1)};
  std::ostringstream out, err;
  o.status = dispatch("tessera — a test program", "9.8.7", commands, args, out, err);
  o.out = out.str();
  o.err = err.str();
  return o;
}

TEST(Dispatch, EveryWordAfterTheCommandGoesToItVerbatim) {
  const std::vector<std::string> words = {"--", "-x", "--help", "erase", "-", "--version", "a=b"};
  std::vector<std::string> args = {"paint"};
  args.insert(args.end(), words.begin(), words.end());
  const Outcome o = run(args);
  EXPECT_EQ(o.ran, "paint");
  EXPECT_EQ(o.args, words);
  EXPECT_EQ(o.status, 0);
  EXPECT_EQ(o.out, "paint ran\n");
  EXPECT_EQ(o.err, "");
  // The command's exit status is the program's.
  const Outcome erase = run({"erase"});
  EXPECT_EQ(erase.ran, "erase");
  EXPECT_TRUE(erase.args.empty());
  EXPECT_EQ(erase.status, 1);
}

TEST(Dispatch, HelpListsEveryCommandWithItsUsageLine) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{{"--help"}, {"-h"}, {"help"}}) {
    const Outcome o = run(args);
    EXPECT_EQ(o.status, 0) << args[0];
    EXPECT_EQ(o.ran, "") << args[0];
    EXPECT_EQ(o.out,
              "usage: tessera [options] COMMAND ...\n"
              "\n"
              "tessera — a test program\n"
              "\n"
              "  -h, --help             show this help\n"
              "  --version              print the version\n"
              "\n"
              "commands:\n"
              "  paint                  does paint\n"
              "                         usage: tessera paint FILE [options]\n"
              "  erase                  does erase\n"
              "                         usage: tessera erase [options]\n"
              "\n"
              "Run tessera COMMAND --help for the options of a command.\n")
        << args[0];
  }
}

// `tessera help NAME` prints that command's whole help, as `tessera NAME --help` would.
TEST(Dispatch, HelpWithACommandNamePrintsThatCommandsHelp) {
  const Outcome paint = run({"help", "paint"});
  EXPECT_EQ(paint.status, 0);
  EXPECT_EQ(paint.ran, "");
  EXPECT_EQ(paint.out, "usage: tessera paint FILE [options]\n\nMore.\n");
  const Outcome erase = run({"help", "erase"});
  EXPECT_EQ(erase.out, "usage: tessera erase [options]\n\nMore.\n");
  const Outcome unknown = run({"help", "draw"});
  EXPECT_EQ(unknown.status, 2);
  EXPECT_EQ(unknown.err, "tessera: unknown command 'draw' (see tessera --help)\n");
  EXPECT_EQ(unknown.out, "");
  const Outcome two = run({"help", "paint", "erase"});
  EXPECT_EQ(two.status, 2);
  EXPECT_EQ(two.err, "tessera: help takes at most one command name (see tessera --help)\n");
}

TEST(Dispatch, VersionPrintsTheVersion) {
  for (const char* word : {"--version", "version"}) {
    const Outcome o = run({word});
    EXPECT_EQ(o.status, 0);
    EXPECT_EQ(o.out, "tessera 9.8.7\n");
    EXPECT_EQ(o.ran, "");
  }
}

TEST(Dispatch, UsageErrorsExitTwoNamingTheWord) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{}, "tessera: no command (see tessera --help)\n"},
      {{"draw", "-o", "x"}, "tessera: unknown command 'draw' (see tessera --help)\n"},
      {{"--threads", "2", "paint"}, "tessera: unknown option '--threads' (see tessera --help)\n"},
      {{"--version=2"}, "tessera: --version takes no value (see tessera --help)\n"},
      {{"--help", "--help"}, "tessera: -h/--help is given more than once\n"},
  };
  for (const auto& [args, message] : cases) {
    const Outcome o = run(args);
    EXPECT_EQ(o.status, 2) << message;
    EXPECT_EQ(o.err, message);
    EXPECT_EQ(o.out, "");
    EXPECT_EQ(o.ran, "");
  }
}

}  // namespace
}  // namespace tessera::cli
