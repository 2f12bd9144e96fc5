/// @file enum_names.hpp
/// One value <-> name table per option enum, read by to_string, from_string and the error that lists
/// the accepted names, so that each name is written once.
///
/// An option enum E specialises EnumTable<E> beside its declaration:
///
///     template <>
///     struct EnumTable<CornerBlendKind> {
///       static constexpr const char* field = "CornerBlend.kind";  // the InputError field of a bad name
///       static constexpr std::array<std::pair<CornerBlendKind, const char*>, 2> entries{
///           {{CornerBlendKind::arc, "arc"}, {CornerBlendKind::g2, "g2"}}};
///     };
///
/// The binding exposes each table as a Python enum whose constructor takes the name (bind_enum in
/// cpp/bindings/bind.hpp), and the configuration schema takes its choices from it.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>

#include "tetraj/types.hpp"

namespace tetraj {

/// Specialised once per option enum (see the file comment).
template <class E>
struct EnumTable;

/// The name of `value` ("unknown" for a value outside the table, e.g. a cast integer).
template <class E>
const char* to_string(E value) {
  for (const auto& [v, name] : EnumTable<E>::entries)
    if (v == value) return name;
  return "unknown";
}

/// The entry named `name`, or none (for a caller that words its own refusal).
template <class E>
std::optional<E> find_named(const std::string& name) {
  for (const auto& [v, n] : EnumTable<E>::entries)
    if (name == n) return v;
  return std::nullopt;
}

/// Whether `value` is an entry of its table (not an integer cast to the enum).
template <class E>
bool is_named(E value) {
  for (const auto& entry : EnumTable<E>::entries)
    if (entry.first == value) return true;
  return false;
}

/// The accepted names in table order, separated by ", ".
template <class E>
std::string enum_names() {
  std::string out;
  for (const auto& entry : EnumTable<E>::entries) {
    if (!out.empty()) out += ", ";
    out += entry.second;
  }
  return out;
}

/// Inverse of to_string.
/// @throws InputError(field, "expected one of <names>, got '<name>'"); field defaults to the table's.
template <class E>
E from_string(const std::string& name, const std::string& field = EnumTable<E>::field) {
  for (const auto& [v, n] : EnumTable<E>::entries)
    if (name == n) return v;
  throw InputError(field, "expected one of " + enum_names<E>() + ", got '" + name + "'");
}

/// Refuses a value outside the table (an integer cast to the enum).
/// @throws InputError(field, "expected one of <names>, got <integer>").
template <class E>
void check_named(E value, const std::string& field = EnumTable<E>::field) {
  if (!is_named(value))
    throw InputError(
        field, "expected one of " + enum_names<E>() + ", got " + std::to_string(static_cast<int>(value)));
}

}  // namespace tetraj
