#pragma once
// The `ura` config section: which coded-aperture family, its order and the 2-D shape.
#include <cstdint>
#include <string>

#include "common/config/config_node.h"
#include "common/ura/coded_aperture.h"

namespace lwir::ura {

struct UraConfig {
  ApertureFamily family = ApertureFamily::singer;
  std::uint64_t order = 0;  // q (singer, a prime power) or p (mura, a prime = 1 mod 4)
  int width = 0;            // resolved r
  int height = 0;           // resolved s
  bool single_aperture() const { return family == ApertureFamily::single; }
};

// Reads and validates the section (keys: family, q, mura_order, width, height, target_aspect;
// "single" takes width and height only);
// resolves the shape from explicit width/height or the coprime shape nearest target_aspect.
UraConfig parse_ura_config(config::ConfigNode& node);

CodedAperture build_coded_aperture(const UraConfig& config);

}  // namespace lwir::ura
