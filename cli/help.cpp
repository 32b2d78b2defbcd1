// help.cpp — help text generated from an App's declared options; see help.h.
#include "cli/help.h"

#include <sstream>
#include <vector>

namespace tessera::cli {
namespace {

// Where descriptions start: two spaces of indent, then 23 columns for the
// names, so the longest ("--mask-ids A_IDS B_IDS") still fits on its line.
constexpr std::size_t kDescriptionColumn = 25;

bool shown(const CLI::Option& option) { return !option.get_group().empty(); }
bool isRequired(const CLI::Option& option) { return option.get_group() == kRequiredGroup; }

// "-o, --output" (short names first), or a positional's value name.
std::string names(const CLI::Option& option) {
  if (option.get_positional()) return option.get_type_name();
  std::string text;
  for (const std::string& s : option.get_snames()) text += (text.empty() ? "-" : ", -") + s;
  for (const std::string& l : option.get_lnames()) text += (text.empty() ? "--" : ", --") + l;
  return text;
}

// The option as the usage line shows it: its first name and its value name.
std::string shortForm(const CLI::Option& option) {
  if (option.get_positional()) return option.get_type_name();
  std::string text = option.get_snames().empty() ? "--" + option.get_lnames().front() : "-" + option.get_snames().front();
  if (option.get_type_size() != 0) text += " " + option.get_type_name();
  return text;
}

// One entry: the left column, then the description from kDescriptionColumn,
// on the next line when the left column is too wide; the description's own
// line breaks continue at the same column.
void entry(std::ostringstream& out, const std::string& left, const std::string& description) {
  std::string line = "  " + left;
  if (line.size() + 1 > kDescriptionColumn) {
    out << line << "\n";
    line.clear();
  }
  line.resize(kDescriptionColumn, ' ');
  out << line;
  for (const char c : description) {
    out << c;
    if (c == '\n') out << std::string(kDescriptionColumn, ' ');
  }
  out << "\n";
}

}  // namespace

CLI::Option* required(CLI::Option* option) { return option->group(kRequiredGroup); }

std::string commandName(const CLI::App& app) {
  return app.get_name().empty() ? std::string("tessera") : "tessera " + app.get_name();
}

std::string usageLine(const CLI::App& app) {
  std::string line = commandName(app);
  const std::vector<const CLI::Option*> options = app.get_options();
  for (const CLI::Option* o : options) {
    if (o->get_positional() && shown(*o)) line += " " + (isRequired(*o) ? shortForm(*o) : "[" + shortForm(*o) + "]");
  }
  bool others = false;
  for (const CLI::Option* o : options) {
    if (o->get_positional() || !shown(*o)) continue;
    if (isRequired(*o)) {
      line += " " + shortForm(*o);
    } else {
      others = true;
    }
  }
  if (others) line += " [options]";
  if (!app.get_subcommands([](const CLI::App* s) { return !s->get_group().empty(); }).empty()) line += " COMMAND ...";
  return line;
}

std::string HelpFormatter::make_help(const CLI::App* app, std::string, CLI::AppFormatMode) const {
  std::ostringstream out;
  out << "usage: " << usageLine(*app) << "\n";
  if (!app->get_description().empty()) out << "\n" << app->get_description() << "\n";
  std::vector<const CLI::Option*> options = app->get_options([](const CLI::Option* o) { return shown(*o); });
  if (!options.empty()) out << "\n";
  for (const CLI::Option* o : options) {
    const bool value = !o->get_positional() && o->get_type_size() != 0;
    entry(out, names(*o) + (value ? " " + o->get_type_name() : ""), o->get_description());
  }
  const std::vector<const CLI::App*> commands =
      app->get_subcommands([](const CLI::App* s) { return !s->get_group().empty(); });
  if (!commands.empty()) out << "\ncommands:\n";
  for (const CLI::App* c : commands) entry(out, c->get_name(), c->get_description());
  if (!app->get_footer().empty()) out << "\n" << app->get_footer() << "\n";
  return out.str();
}

}  // namespace tessera::cli
