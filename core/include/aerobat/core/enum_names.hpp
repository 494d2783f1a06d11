#pragma once
/// \file enum_names.hpp
/// A table of (enum value, name) pairs: the one home of an enum's spelling in YAML, on the
/// command line and in outputs. ConfigNode::getEnum parses with it; enumName prints with it.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace aerobat::core {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

/// The name of `v` in `table` ("?" if the table lacks it: a bug caught by modes_test).
template <typename E, std::size_t N>
[[nodiscard]] constexpr std::string_view enumName(const std::array<EnumName<E>, N>& table, E v) noexcept {
  for (const auto& e : table) {
    if (e.value == v) return e.name;
  }
  return "?";
}

/// The value named `text` in `table`, if any.
template <typename E, std::size_t N>
[[nodiscard]] constexpr std::optional<E> parseEnum(const std::array<EnumName<E>, N>& table, std::string_view text) noexcept {
  for (const auto& e : table) {
    if (text == e.name) return e.value;
  }
  return std::nullopt;
}

/// Every name of `table`, in order (for "allowed: …" messages).
template <typename E, std::size_t N>
[[nodiscard]] std::vector<std::string> enumNames(const std::array<EnumName<E>, N>& table) {
  std::vector<std::string> out;
  out.reserve(N);
  for (const auto& e : table) out.emplace_back(e.name);
  return out;
}

}  // namespace aerobat::core
