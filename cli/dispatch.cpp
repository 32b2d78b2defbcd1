// dispatch.cpp — the top level of `tessera` through CLI11; see dispatch.h.
#include "cli/dispatch.h"

#include <memory>

#include "cli/command_line.h"

namespace tessera::cli {
namespace {

std::string firstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace

int dispatch(std::string_view description, std::string_view version, std::span<const Subcommand> commands,
             std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  // The top level's name is empty: its help and messages call it "tessera".
  const std::unique_ptr<CLI::App> app =
      makeApp("", std::string(description), "Run tessera COMMAND --help for the options of a command.");
  bool help = false, showVersion = false;
  addFlag(*app, "-h,--help", help, "show this help");
  addFlag(*app, "--version", showVersion, "print the version");
  for (const Subcommand& command : commands) {
    const std::string usage = command.help ? firstLine(command.help()) : std::string();
    CLI::App* sub = app->add_subcommand(command.name, command.summary + (usage.empty() ? "" : "\n" + usage));
    sub->set_help_flag();  // `tessera NAME --help` is the command's (it never reaches CLI11 here)
  }
  // The words the earlier dispatch also took as commands; not listed in the help.
  app->add_subcommand("help")->group("");
  app->add_subcommand("version")->group("");

  // Not app->help(): that gives the help of the subcommand parsed, if any.
  auto topHelp = [&] { return app->get_formatter()->make_help(app.get(), "", CLI::AppFormatMode::Normal); };
  try {
    // The top level's words: its options and the command's name (CLI11
    // picks the subcommand by it, or names it as an unknown command).
    std::size_t end = 0;
    while (end < args.size() && args[end].starts_with('-') && args[end] != "-") ++end;
    if (end < args.size()) ++end;
    parse(*app, args.first(end));
    if (help) {
      out << topHelp();
      return 0;
    }
    if (showVersion) {
      out << "tessera " << version << "\n";
      return 0;
    }
    for (const Subcommand& command : commands) {
      if (app->got_subcommand(command.name)) return command.run(args.subspan(end), out, err);
    }
    if (app->got_subcommand("help")) {
      // `tessera help COMMAND` is `tessera COMMAND --help`; alone, the top level's help.
      const std::span<const std::string> rest = args.subspan(end);
      if (rest.empty()) {
        out << topHelp();
        return 0;
      }
      if (rest.size() > 1) throw UsageError("help takes at most one command name (see tessera --help)");
      for (const Subcommand& command : commands) {
        if (command.name == rest[0] && command.help) {
          out << command.help();
          return 0;
        }
      }
      throw UsageError("unknown command '" + rest[0] + "' (see tessera --help)");
    }
    if (app->got_subcommand("version")) {
      out << "tessera " << version << "\n";
      return 0;
    }
    throw UsageError("no command (see tessera --help)");
  } catch (const UsageError& e) {
    err << "tessera: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace tessera::cli
