#pragma once
// Parsing request and spec-file text as JSON, with the errors of docs/API.md: 400 bad_json for
// text that is not JSON, and 422 invalid_field naming the field for a number that overflows a
// double (1e999), which nlohmann rejects while parsing, before any field reader could see it.
#include <string>

#include <nlohmann/json.hpp>

#include "api_error.hpp"

namespace quadlab::server {

nlohmann::json parse_json(const std::string& text);

}  // namespace quadlab::server
