#include "common/ura/ura_config.h"

#include <fmt/format.h>

#include <vector>

#include "common/config/config_enum.h"
#include "common/ura/number_theory.h"

namespace lwir::ura {
namespace {

std::string list_shapes(const std::vector<std::pair<int, int>>& shapes) {
  std::vector<std::string> names;
  for (const auto& [width, height] : shapes) names.push_back(fmt::format("{}x{}", width, height));
  return names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "));
}

}  // namespace

UraConfig parse_ura_config(config::ConfigNode& node) {
  UraConfig config;
  config.family = config::get_enum(node, "family", kApertureFamilyNames, ApertureFamily::singer);
  if (config.family == ApertureFamily::singer) {
    node.reject_if_present("mura_order", "only used when ura.family is \"mura\"");
    const auto q = node.get_int("q", 2, 1000);
    if (!as_prime_power(static_cast<std::uint64_t>(q)))
      node.fail("q", fmt::format("{} is not a prime power", q));
    config.order = static_cast<std::uint64_t>(q);
    const std::uint64_t v = config.order * config.order + config.order + 1;
    const auto shapes = coprime_shapes(v);
    if (node.has("width") || node.has("height")) {
      node.reject_if_present("target_aspect", "give either width and height or target_aspect");
      const auto width = node.get_int("width", 2, 1 << 20);
      const auto height = node.get_int("height", 2, 1 << 20);
      if (static_cast<std::uint64_t>(width * height) != v ||
          gcd(static_cast<std::uint64_t>(width), static_cast<std::uint64_t>(height)) != 1)
        node.fail("width", fmt::format("{}x{} is not a coprime factorisation of v = q^2+q+1 = {} "
                                       "(coprime shapes: {})",
                                       width, height, v, list_shapes(shapes)));
      config.width = static_cast<int>(width);
      config.height = static_cast<int>(height);
    } else {
      const double aspect = node.get_number("target_aspect", 0.01, 100.0, 4.0 / 3.0);
      if (shapes.empty())
        node.fail("q", fmt::format("v = q^2+q+1 = {} is a prime or a prime power, so it has no "
                                   "coprime factorisation r x s to fold into; choose another q",
                                   v));
      std::tie(config.width, config.height) = coprime_shape_nearest_aspect(v, aspect);
    }
  } else if (config.family == ApertureFamily::single) {
    for (const char* key : {"q", "mura_order", "target_aspect"})
      node.reject_if_present(key,
                             "ura.family \"single\" (one aperture: a lens or pinhole camera) "
                             "takes only width and height");
    config.width = static_cast<int>(node.get_int("width", 2, 1 << 14));
    config.height = static_cast<int>(node.get_int("height", 2, 1 << 14));
  } else {
    node.reject_if_present("q", "only used when ura.family is \"singer\"");
    node.reject_if_present("width", "a MURA is square: its size is mura_order");
    node.reject_if_present("height", "a MURA is square: its size is mura_order");
    node.reject_if_present("target_aspect", "a MURA is square: its size is mura_order");
    const auto p = node.get_int("mura_order", 5, 1000);
    if (!is_prime(static_cast<std::uint64_t>(p)) || p % 4 != 1)
      node.fail("mura_order", fmt::format("{} is not a prime of the form 4m + 1", p));
    config.order = static_cast<std::uint64_t>(p);
    config.width = config.height = static_cast<int>(p);
  }
  node.finish();
  return config;
}

CodedAperture build_coded_aperture(const UraConfig& config) {
  if (config.family == ApertureFamily::mura) return mura(config.order);
  if (config.family == ApertureFamily::single) return single_aperture(config.width, config.height);
  return singer_ura(config.order, config.width, config.height);
}

}  // namespace lwir::ura
