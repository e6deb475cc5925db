#pragma once
// Typed reads of JSON values that name the field at fault: every reader throws ApiError 422
// (invalid_field) with `path` as the field, so "controller.schedule[2].Q[4]" reaches the user.
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api_error.hpp"
#include "quadlab/enum_names.hpp"
#include "quadlab/types.hpp"

namespace quadlab::server::fields {

using nlohmann::json;

// "model" + "mass" → "model.mass"; "" + "horizon" → "horizon".
std::string member(const std::string& path, std::string_view key);
// "controller.R" + 1 → "controller.R[1]".
std::string element(const std::string& path, std::size_t index);

// Throws unless v is an object whose keys are all in `known` (naming the first unknown key).
void expect_object(const json& v, const std::string& path, std::initializer_list<std::string_view> known);

double number(const json& v, const std::string& path);  // finite: no NaN, no ±inf (e.g. 1e999)
int integer(const json& v, const std::string& path);    // integral (2 and 2.0) and within int
std::uint64_t unsigned_integer(const json& v, const std::string& path);
bool boolean(const json& v, const std::string& path);
std::string string(const json& v, const std::string& path);

// The index of v in `names`; the message lists them.
int one_of(const json& v, const std::string& path, std::span<const std::string_view> names);

// The enum named by v, from the enum's one name table (quadlab/enum_names.hpp).
template <class E>
E enum_value(const json& v, const std::string& path) {
  return static_cast<E>(one_of(v, path, names_of<E>()));
}

// Arrays of exactly 6 or 2 finite numbers.
Vec6 vec6(const json& v, const std::string& path);
Vec2 vec2(const json& v, const std::string& path);

}  // namespace quadlab::server::fields
