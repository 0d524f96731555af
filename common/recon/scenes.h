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

// The misalignment study's target (paper Fig. 9, 10): thin cool threads of a lace (diagonal
// threads and rings) before a uniform hot background, [height][width], 0.3 on 0.85.
std::vector<double> lace_target(int width, int height);

// Draws from the scene prior that U* is fitted on (recon/ustar_scene_objective.h): even indices
// are smooth random fields (white noise blurred cyclically by a Gaussian of 0.7-4 cells, scaled
// to [0, 1]; the texture of thermal scenes), odd indices the four kinds above with random
// parameters (make_scenes with its own seed).
std::vector<Scene> make_training_scenes(int width, int height, int count, std::uint64_t seed);

}  // namespace lwir::recon
