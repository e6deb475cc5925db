// libFuzzer: a spec document as the CLI and POST /api/runs read it, text → parse_json →
// spec_from_json (merge over the scenario's defaults, validation). Either a Spec that validates and
// survives the JSON round trip unchanged, or an ApiError of the documented kinds.
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "json_parse.hpp"
#include "spec_codec.hpp"

using nlohmann::json;
using quadlab::server::ApiError;
using quadlab::server::ErrorCode;
using quadlab::fuzz::describe;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > quadlab::server::kMaxDocumentBytes) return 0;  // refused before parsing (413, exit 2)
  const std::string text(reinterpret_cast<const char*>(data), size);
  json partial;
  try {
    partial = quadlab::server::parse_json(text);
  } catch (const ApiError&) {
    return 0;  // fuzz_json_parse checks these
  }
  try {
    const quadlab::Spec spec = quadlab::server::spec_from_json(partial);
    quadlab::server::validate(spec);  // throws if merge let an invalid spec through
    const json full = quadlab::server::spec_to_json(spec);
    const quadlab::Spec again = quadlab::server::spec_from_json(full);
    QUADLAB_FUZZ_CHECK(quadlab::server::spec_to_json(again) == full, full.dump());
    // A second merge of the same partial over the result changes nothing more.
    const quadlab::Spec twice = quadlab::server::merge_spec(spec, partial);
    QUADLAB_FUZZ_CHECK(quadlab::server::spec_to_json(twice) == full, full.dump());
  } catch (const ApiError& e) {
    QUADLAB_FUZZ_CHECK(e.status == 422 && e.code == ErrorCode::invalid_field, describe(e));
    QUADLAB_FUZZ_CHECK(!std::string(e.what()).empty(), describe(e));
    QUADLAB_FUZZ_CHECK(e.field.find('\0') == std::string::npos, describe(e));
  }
  return 0;
}
