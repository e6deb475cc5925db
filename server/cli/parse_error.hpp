#pragma once
// CLI11's parse errors as the CLI's other errors are written: one line "error: <option>: <message>"
// (CLI11's own are two lines, and some do not start with the option's name).
#include <string>

#include <CLI/CLI.hpp>

namespace quadlab::server {

// The line, without its newline, for an error that is not --help or --version.
std::string parse_error_line(const CLI::ParseError& e);

// --seed: an integer in [0, 2⁶⁴), digits only (CLI11's NonNegativeNumber prints DBL_MAX in full).
CLI::Validator seed_validator();

}  // namespace quadlab::server
