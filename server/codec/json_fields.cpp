#include "json_fields.hpp"

#include <cmath>
#include <limits>

namespace quadlab::server::fields {

namespace {

// How a wrong value reads in a message: a short JSON rendering (never the whole of a big array).
std::string shown(const json& v) {
  std::string s = v.dump();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

void numbers(const json& v, const std::string& path, double* out, std::size_t n) {
  if (!v.is_array() || v.size() != n)
    throw invalid_field(path, "must be an array of " + std::to_string(n) + " numbers");
  for (std::size_t i = 0; i < n; ++i) out[i] = number(v[i], element(path, i));
}

}  // namespace

std::string member(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string element(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

void expect_object(const json& v, const std::string& path, std::initializer_list<std::string_view> known) {
  if (!v.is_object()) throw invalid_field(path, "must be a JSON object");
  for (const auto& item : v.items()) {
    bool found = false;
    for (std::string_view k : known) found = found || k == item.key();
    if (!found) throw invalid_field(member(path, item.key()), "unknown field");
  }
}

double number(const json& v, const std::string& path) {
  if (!v.is_number()) throw invalid_field(path, "must be a finite number, not " + shown(v));
  const double x = v.get<double>();
  // nlohmann reads 1e999 as inf; JSON has no NaN, but a spec built in C++ may carry one.
  if (!std::isfinite(x)) throw invalid_field(path, "must be a finite number");
  return x;
}

int integer(const json& v, const std::string& path) {
  const double x = number(v, path);
  if (std::floor(x) != x) throw invalid_field(path, "must be an integer, not " + shown(v));
  if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
    throw invalid_field(path, "is out of range");
  return v.is_number_integer() ? v.get<int>() : static_cast<int>(x);
}

std::uint64_t unsigned_integer(const json& v, const std::string& path) {
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (v.is_number_integer()) throw invalid_field(path, "must be a non-negative integer");
  const double x = number(v, path);
  if (std::floor(x) != x || x < 0 || x >= 18446744073709551616.0)
    throw invalid_field(path, "must be a non-negative integer below 2^64");
  return static_cast<std::uint64_t>(x);
}

bool boolean(const json& v, const std::string& path) {
  if (!v.is_boolean()) throw invalid_field(path, "must be true or false, not " + shown(v));
  return v.get<bool>();
}

std::string string(const json& v, const std::string& path) {
  if (!v.is_string()) throw invalid_field(path, "must be a string, not " + shown(v));
  return v.get<std::string>();
}

int one_of(const json& v, const std::string& path, std::span<const std::string_view> names) {
  std::string list;
  int i = 0;
  for (std::string_view name : names) {
    if (v.is_string() && v.get_ref<const std::string&>() == name) return i;
    list += (i++ ? ", " : "") + std::string(name);
  }
  throw invalid_field(path, "must be one of " + list + ", not " + shown(v));
}

Vec6 vec6(const json& v, const std::string& path) {
  Vec6 out;
  numbers(v, path, out.data(), 6);
  return out;
}

Vec2 vec2(const json& v, const std::string& path) {
  Vec2 out;
  numbers(v, path, out.data(), 2);
  return out;
}

}  // namespace quadlab::server::fields
