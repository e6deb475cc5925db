#pragma once
// What the CLI's commands share: reading their input files, and their error exits.
#include <exception>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "api_error.hpp"
#include "cli.hpp"

namespace quadlab::server {

// The JSON document in file `path` ("-": stdin; empty: {}), at most kMaxDocumentBytes. Throws
// ApiError naming `option` for an unreadable file or text that is not JSON.
nlohmann::json read_json_file(const std::string& path, const std::string& option = "--spec");

// Runs a command's body and turns what it throws into cli.hpp's exit codes: an ApiError is bad
// input, written as one line "error: <field>: <message>"; anything else is 1.
template <class Body>
int exit_code_of(std::ostream& err, Body&& body) {
  try {
    return body();
  } catch (const ApiError& e) {
    err << "error: " << (e.field.empty() ? "" : e.field + ": ") << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace quadlab::server
