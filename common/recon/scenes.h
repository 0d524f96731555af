#pragma once
// Deterministic test scenes on the direction grid (height x width, values in [0, 1]) for choosing
// the regularisation and for the quality report: bars, edges, point sources and smooth thermal
// blobs (people-sized warm ellipses on a cooler gradient).
#include <cstdint>
#include <string>
#include <vector>

namespace lwir::recon {

struct Scene {
  std::string name;
  std::vector<double> values;  // [height][width]
};

std::vector<Scene> make_scenes(int width, int height, int count, std::uint64_t seed);

}  // namespace lwir::recon
