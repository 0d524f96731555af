#pragma once
// A config key that names a kind (core/named_enum.h): validated against the enum's names, so
// that an unknown name is refused naming the key and the names allowed.
#include <optional>
#include <string>
#include <type_traits>

#include "common/config/config_node.h"
#include "common/core/named_enum.h"

namespace lwir::config {

template <class Enum, std::size_t N>
Enum get_enum(ConfigNode& node, const std::string& key, const EnumNames<Enum, N>& names,
              std::type_identity_t<std::optional<Enum>> default_value = std::nullopt) {
  const auto name = node.get_string(
      key, all_names(names),
      default_value ? std::optional<std::string>(name_of(*default_value, names)) : std::nullopt);
  return *value_named(name, names);
}

}  // namespace lwir::config
