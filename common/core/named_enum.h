#pragma once
// Kinds that configs and artifacts name (a noise model, an aperture family, a mask kind, a
// decoder): each enum has one table of names, the only place its strings appear. Parsers turn a
// name into a value (config::get_enum), logs and artifacts a value into its name (name_of); code
// between them compares values, never strings.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lwir {

template <class Enum>
struct EnumName {
  Enum value;
  std::string_view name;
};
template <class Enum, std::size_t N>
using EnumNames = std::array<EnumName<Enum>, N>;

template <class Enum, std::size_t N>
std::string name_of(Enum value, const EnumNames<Enum, N>& names) {
  for (const auto& entry : names)
    if (entry.value == value) return std::string(entry.name);
  return "unknown";
}

template <class Enum, std::size_t N>
std::optional<Enum> value_named(std::string_view name, const EnumNames<Enum, N>& names) {
  for (const auto& entry : names)
    if (entry.name == name) return entry.value;
  return std::nullopt;
}

template <class Enum, std::size_t N>
std::vector<std::string> all_names(const EnumNames<Enum, N>& names) {
  std::vector<std::string> result;
  for (const auto& entry : names) result.emplace_back(entry.name);
  return result;
}

}  // namespace lwir
