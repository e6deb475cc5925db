#pragma once
// What the fuzz targets share: a failed property aborts with a message (libFuzzer then saves the
// input as crash-*), and the JSON depth computed without recursion.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "api_error.hpp"

namespace quadlab::fuzz {

[[noreturn]] inline void fail(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "fuzz property failed: %s %s\n", what, detail.c_str());
  std::abort();
}

// "422 invalid_field [model.mass] must be ...", for a failed property's message.
inline std::string describe(const server::ApiError& e) {
  return std::to_string(e.status) + " " + std::string(name_of(e.code)) + " [" + e.field + "] " + e.what();
}

#define QUADLAB_FUZZ_CHECK(cond, detail) \
  do {                                   \
    if (!(cond)) ::quadlab::fuzz::fail(#cond, (detail)); \
  } while (0)

// The deepest nesting of arrays and objects in `text`, by nlohmann's (iterative) SAX parser;
// -1 when the text is not JSON for nlohmann (a syntax error, or a number that overflows).
class DepthSax : public nlohmann::json::json_sax_t {
 public:
  using json = nlohmann::json;
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t& s) override { return note_string(s); }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return open(); }
  bool key(string_t& k) override { return note_string(k); }
  bool end_object() override { return --depth_, true; }
  bool start_array(std::size_t) override { return open(); }
  bool end_array() override { return --depth_, true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    error_id = e.id;
    return false;
  }

  int max_depth = 0;
  int error_id = 0;         // 101 syntax, 406 overflow, ...
  bool nul_in_string = false;

 private:
  bool open() {
    max_depth = std::max(max_depth, ++depth_);
    return true;
  }
  bool note_string(const string_t& s) {
    nul_in_string = nul_in_string || s.find('\0') != std::string::npos;
    return true;
  }
  int depth_ = 0;
};

inline DepthSax scan_json(const std::string& text) {
  DepthSax sax;
  if (!nlohmann::json::sax_parse(text, &sax) && sax.error_id == 0) sax.error_id = -1;
  return sax;
}

}  // namespace quadlab::fuzz
