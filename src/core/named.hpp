#pragma once
/// Named choices: every enum a user names in a file or on the command line has one
/// table of {value, name} (`names(E{})`, found by argument-dependent lookup, next to
/// the enum). Reading a name (TOML, JSON, the command line), writing one (`name_of`)
/// and listing the known ones in a message or in help text (`known_names`) all go
/// through that table, so a new choice is one row of it.
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace aeoss {

template <class E>
struct Named {
  E value;
  std::string_view name;
};

/// The name of `value` in its table ("?" for a value the table lacks).
template <class E>
std::string_view name_of(E value) {
  for (const auto& entry : names(E{}))
    if (entry.value == value) return entry.name;
  return "?";
}

/// The value named `name`, or nullopt.
template <class E>
std::optional<E> value_named(std::string_view name) {
  for (const auto& entry : names(E{}))
    if (entry.name == name) return entry.value;
  return std::nullopt;
}

/// Every name of the table in order, joined by `separator` ("png, png16, tiff, exr").
template <class E>
std::string known_names(std::string_view separator = ", ") {
  std::string out;
  for (const auto& entry : names(E{})) {
    if (!out.empty()) out += separator;
    out += entry.name;
  }
  return out;
}

}  // namespace aeoss
