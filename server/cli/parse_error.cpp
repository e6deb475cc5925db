#include "parse_error.hpp"

#include <charconv>
#include <cstdint>
#include <regex>
#include <sstream>
#include <vector>

namespace quadlab::server {

namespace {

// CLI11 2.x's messages that do not begin with "<name>: ": its errors carry no field, so the name
// is read from where each message puts it.
struct Pattern {
  std::regex re;
  const char* format;  // the line after "error: ", "<name>: <message>", from re's groups
};

const std::vector<Pattern>& patterns() {
  static const std::vector<Pattern> list = {
      {std::regex("^Could not convert: (\\S+) = (.*)$"), "$1: not a valid value: $2"},
      {std::regex("^The value (.*) is not an allowed value for (\\S+)$"), "$2: not an allowed value: $1"},
      {std::regex("^(\\S+) is required$"), "$1: is required"},
      {std::regex("^(A subcommand|Requires at least 1 subcommands?).*$"),
       "command: is required (run, scenarios, compare, sweep or serve)"},
      {std::regex("^Expected (?:exactly|at least) (\\d+) arguments? to (\\S+), got (\\d+)$"),
       "$2: needs $1 value(s), got $3"},
      {std::regex("^(\\S+) requires (.*)$"), "$1: requires $2"},
      {std::regex("^(\\S+) excludes (.*)$"), "$1: cannot be given with $2"},
  };
  return list;
}

// CLI11 lists unexpected arguments last first; the first of them is the one to name.
std::string extras_line(const std::string& list) {
  std::vector<std::string> args;
  std::istringstream in(list);
  for (std::string a; in >> a;) args.insert(args.begin(), a);
  std::string line = "error: " + args.front() + ": not expected here";
  if (args.size() > 1) {
    line += " (after it:";
    for (std::size_t i = 1; i < args.size(); ++i) line += " " + args[i];
    line += ")";
  }
  return line;
}

}  // namespace

std::string parse_error_line(const CLI::ParseError& e) {
  std::string what = e.what();
  for (char& c : what)
    if (c == '\n') c = ' ';
  while (!what.empty() && what.back() == ' ') what.pop_back();
  static const std::regex extras("^The following arguments? (?:was|were) not expected: (.+)$");
  std::smatch m;
  if (std::regex_match(what, m, extras)) return extras_line(m[1]);
  for (const Pattern& p : patterns())
    if (std::regex_match(what, p.re)) return "error: " + std::regex_replace(what, p.re, p.format);
  return "error: " + what;  // ValidationError and most others already read "<name>: <message>"
}

CLI::Validator seed_validator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ec != std::errc() || ptr != end) return "must be an integer in [0, 2^64), not " + text;
        return "";
      },
      "UINT64");
}

}  // namespace quadlab::server
