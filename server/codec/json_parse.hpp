#pragma once
// Parsing request and spec-file text as JSON, with the errors of docs/API.md: 400 bad_json for
// text that is not JSON (a NUL byte included), 400 too_deep for a value nested deeper than
// kMaxJsonDepth, and 422 invalid_field naming the field for a number that overflows a double
// (1e999), which nlohmann rejects while parsing, before any field reader could see it, or for a key
// or string with a NUL character (\u0000), which no field takes. The first problem in the text
// decides, except that an overflowing number is a 422 only if the rest of the text is JSON.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "api_error.hpp"

namespace quadlab::server {

// The deepest spec is spec.controller.schedule[i].Q[j] (six levels); anything far deeper is not a
// spec, and every recursive walk of a json value (copy, merge, validation) is bounded by it.
inline constexpr int kMaxJsonDepth = 32;
// A request body or a --spec file: 1 MiB, far above any real spec (a long schedule is ~100 KiB).
inline constexpr std::size_t kMaxDocumentBytes = 1 << 20;

nlohmann::json parse_json(const std::string& text);

}  // namespace quadlab::server
