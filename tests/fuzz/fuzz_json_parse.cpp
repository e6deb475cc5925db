// libFuzzer: the request and --spec parser (server/codec/json_parse.cpp). Any input either parses to a
// value within the depth limit that survives a round trip, or is one of the documented errors, and
// which one follows from what the text is (checked against nlohmann's own SAX reading of it).
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "json_parse.hpp"

using nlohmann::json;
using quadlab::fuzz::scan_json;
using quadlab::server::ApiError;
using quadlab::server::ErrorCode;
using quadlab::fuzz::describe;
using quadlab::server::kMaxJsonDepth;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const bool raw_nul = text.find('\0') != std::string::npos;
  const quadlab::fuzz::DepthSax sax = raw_nul ? quadlab::fuzz::DepthSax{} : scan_json(text);
  try {
    const json value = quadlab::server::parse_json(text);
    QUADLAB_FUZZ_CHECK(!raw_nul, "parsed a text with a NUL byte");
    QUADLAB_FUZZ_CHECK(sax.error_id == 0, "parsed what nlohmann refuses");
    QUADLAB_FUZZ_CHECK(sax.max_depth <= kMaxJsonDepth, std::to_string(sax.max_depth));
    QUADLAB_FUZZ_CHECK(!sax.nul_in_string, "a string with a NUL passed");
    // What the server writes back it reads again as the same value.
    const std::string dumped = value.dump(-1, ' ', false, json::error_handler_t::replace);
    if (dumped == value.dump(-1, ' ', false, json::error_handler_t::ignore)) {  // valid UTF-8 throughout
      const json again = quadlab::server::parse_json(dumped);
      QUADLAB_FUZZ_CHECK(again == value, dumped);
    }
  } catch (const ApiError& e) {
    QUADLAB_FUZZ_CHECK(!std::string(e.what()).empty(), describe(e));
    if (raw_nul) {
      QUADLAB_FUZZ_CHECK(e.status == 400 && e.code == ErrorCode::bad_json, describe(e));
    } else if (sax.error_id == 0) {
      // JSON: only the depth limit or a NUL character in a string refuses it.
      if (sax.max_depth > kMaxJsonDepth)
        QUADLAB_FUZZ_CHECK(e.status == 400 && e.code == ErrorCode::too_deep, describe(e));
      else
        QUADLAB_FUZZ_CHECK(sax.nul_in_string && e.status == 422 && e.code == ErrorCode::invalid_field, describe(e));
    } else if (sax.error_id == 406) {
      // An overflowing number first: its 422, or whatever else is wrong after it.
      QUADLAB_FUZZ_CHECK((e.status == 422 && e.code == ErrorCode::invalid_field) ||
                             (e.status == 400 && (e.code == ErrorCode::bad_json || e.code == ErrorCode::too_deep)),
                         describe(e));
    } else {
      // Not JSON: bad_json, unless it nested too deep (or had a NUL string) before the error.
      QUADLAB_FUZZ_CHECK((e.status == 400 && e.code == ErrorCode::bad_json) ||
                             (sax.max_depth > kMaxJsonDepth && e.code == ErrorCode::too_deep) ||
                             (sax.nul_in_string && e.code == ErrorCode::invalid_field),
                         describe(e));
    }
  }
  // Any other exception escapes, and libFuzzer reports it as a crash.
  return 0;
}
