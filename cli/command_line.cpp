#include "cli/command_line.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace tessera::cli {
namespace {

// "-o,--output" as "-o/--output": how the messages name an option.
std::string displayName(const CLI::Option& option) {
  std::string name = option.get_name(false, true);
  std::replace(name.begin(), name.end(), ',', '/');
  return name;
}

std::string seeHelp(const CLI::App& app) { return " (see " + commandName(app) + " --help)"; }

// The option given more often than it takes values: CLI11 has collected all
// its values before its Throw policy rejects the surplus.
const CLI::Option* repeatedOption(const CLI::App& app) {
  for (const CLI::Option* option : app.get_options()) {
    if (option->get_positional()) continue;
    const std::size_t takes = std::size_t(std::max(option->get_items_expected_max(), 1));
    if (option->results().size() > takes) return option;
  }
  return nullptr;
}

// The option CLI11 found without (all of) its values at the end of the
// line: its ArgumentMismatch reads "NAME: N required TYPE missing" (with the
// values it did find, if any, among the option's results).
const CLI::Option* optionMissingValues(const CLI::App& app, const std::string& message) {
  if (!message.ends_with(" missing")) return nullptr;
  for (const CLI::Option* option : app.get_options()) {
    if (!option->get_positional() && message.starts_with(option->get_name() + ": ")) return option;
  }
  return nullptr;
}

}  // namespace

std::unique_ptr<CLI::App> makeApp(std::string_view command, std::string description, std::string footer) {
  auto app = std::make_unique<CLI::App>(std::move(description), std::string(command));
  app->set_help_flag();  // -h/--help is the command's own flag (see command_line.h)
  app->allow_extras();   // collected, and named by parse()
  app->footer(std::move(footer));
  app->formatter(std::make_shared<HelpFormatter>());
  return app;
}

CLI::Option* addFlag(CLI::App& app, const std::string& names, bool& value, const std::string& description) {
  return app.add_flag(names, value, description)
      ->disable_flag_override()
      ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
}

CLI::Option* addValue(CLI::App& app, const std::string& names, std::optional<std::string>& value,
                      const std::string& valueName, const std::string& description) {
  return app.add_option_function<std::string>(names, [&value](const std::string& v) { value = v; }, description)
      ->type_name(valueName);
}

void parse(CLI::App& app, std::span<const std::string> args) {
  // CLI11 takes a vector in reverse order (it pops arguments off the back).
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    if (const CLI::Option* option = repeatedOption(app)) {
      throw UsageError(displayName(*option) + " is given more than once");
    }
    const std::string message = e.what();
    if (const CLI::Option* option = optionMissingValues(app, message)) {
      const int values = option->get_items_expected_min();
      throw UsageError(displayName(*option) + " needs " + (values == 1 ? "a value" : std::to_string(values) + " values") +
                       seeHelp(app));
    }
    // CLI11's FlagOverride error names the flag without its dashes.
    const std::string_view flagOverride = " was given a disallowed flag override";
    if (message.ends_with(flagOverride)) {
      const std::string flag = message.substr(0, message.size() - flagOverride.size());
      throw UsageError((flag.size() == 1 ? "-" : "--") + flag + " takes no value" + seeHelp(app));
    }
    throw UsageError(message + seeHelp(app));
  }
  for (const std::string& extra : app.remaining()) {
    if (extra == "--") continue;  // CLI11 keeps the end-of-options marker among the extras
    if (extra.size() > 1 && extra.front() == '-') throw UsageError("unknown option '" + extra + "'" + seeHelp(app));
    // Where an App has subcommands, a word that is none of them was meant as one.
    if (!std::as_const(app).get_subcommands([](const CLI::App*) { return true; }).empty()) {
      throw UsageError("unknown command '" + extra + "'" + seeHelp(app));
    }
    throw UsageError("unexpected argument '" + extra + "'" + seeHelp(app));
  }
}

}  // namespace tessera::cli
