// help_check.h — a command's generated --help (cli/help.h) against the list
// of its options that a test writes out by hand: the help lists exactly
// those options (each entry line "  -o, --output OUT  ..." names its
// options), and the command's parser accepts each of them. So an option
// declared without help, documented without being declared, or dropped from
// either side fails the test; the list in the test is the independent side.
#pragma once

#include <exception>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace tessera::testing {

// The option names of the entry lines of `help`: a line starting "  -" names
// its options up to the first word that is not an option (the value name or
// the description).
inline std::set<std::string> helpOptionNames(const std::string& help) {
  std::set<std::string> names;
  std::istringstream lines(help);
  std::string line;
  while (std::getline(lines, line)) {
    if (!line.starts_with("  -")) continue;
    std::istringstream words(line);
    std::string word;
    while (words >> word && word.starts_with('-')) {
      if (word.ends_with(',')) word.pop_back();
      names.insert(word);
    }
  }
  return names;
}

// The message of the exception `parse(args)` throws, or "" when it accepts
// `args`: the usageError argument of expectHelpListsExactly.
template <class Parse>
std::function<std::string(const std::vector<std::string>&)> messageOf(Parse parse) {
  return [parse](const std::vector<std::string>& args) -> std::string {
    try {
      parse(args);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
}

// `help` lists exactly `options`, and `usageError(args)` (the parser's
// message for `args`, "" when it accepts them) never calls one of them
// unknown, alone or with a value.
inline void expectHelpListsExactly(const std::string& help, const std::set<std::string>& options,
                                   const std::function<std::string(const std::vector<std::string>&)>& usageError) {
  EXPECT_EQ(helpOptionNames(help), options) << help;
  for (const std::string& option : options) {
    const std::vector<std::string> alone{option}, withValue{option, "1"};
    for (const std::vector<std::string>& args : {alone, withValue}) {
      const std::string message = usageError(args);
      EXPECT_FALSE(message.starts_with("unknown option")) << option << ": " << message;
    }
  }
}

}  // namespace tessera::testing
