#pragma once
// One name table per enum: the JSON codec reads and writes these names, the OpenAPI schema lists
// them, and to_string prints them, so a name is spelt in exactly one place. Each enum's table sits
// beside the enum, as a specialisation of EnumNames in declaration order.
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

namespace quadlab {

template <class E>
struct EnumNames;  // static constexpr std::array<std::string_view, K> names

template <class E>
constexpr std::span<const std::string_view> names_of() {
  return EnumNames<E>::names;
}

template <class E>
constexpr std::string_view name_of(E e) {
  const auto i = static_cast<std::size_t>(e);
  return i < EnumNames<E>::names.size() ? EnumNames<E>::names[i] : std::string_view("unknown");
}

template <class E>
constexpr std::optional<E> from_name(std::string_view name) {
  for (std::size_t i = 0; i < EnumNames<E>::names.size(); ++i)
    if (EnumNames<E>::names[i] == name) return static_cast<E>(i);
  return std::nullopt;
}

}  // namespace quadlab
