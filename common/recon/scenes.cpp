#include "common/recon/scenes.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace lwir::recon {

std::vector<Scene> make_scenes(int width, int height, int count, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Scene> scenes;
  const std::size_t n = std::size_t(width) * height;
  for (int index = 0; index < count; ++index) {
    Scene scene;
    scene.values.assign(n, 0.0);
    auto at = [&](int x, int y) -> double& { return scene.values[std::size_t(y) * width + x]; };
    switch (index % 4) {
      case 0: {  // bars of a random period and orientation
        scene.name = "bars";
        const double period = 3 + 6 * unit(random), angle = 3.14159265 * unit(random);
        for (int y = 0; y < height; ++y)
          for (int x = 0; x < width; ++x)
            at(x, y) =
                std::fmod(std::abs(x * std::cos(angle) + y * std::sin(angle)), period) < period / 2
                    ? 0.9
                    : 0.1;
        break;
      }
      case 1: {  // a slanted edge
        scene.name = "edge";
        const double angle = 0.1 + 0.3 * unit(random);
        const double cx = width * (0.3 + 0.4 * unit(random));
        for (int y = 0; y < height; ++y)
          for (int x = 0; x < width; ++x)
            at(x, y) =
                (x - cx) * std::cos(angle) + (y - height / 2.0) * std::sin(angle) > 0 ? 0.8 : 0.2;
        break;
      }
      case 2: {  // point sources on a dark background
        scene.name = "points";
        for (int k = 0; k < 5; ++k)
          at(int(unit(random) * width), int(unit(random) * height)) = 0.5 + 0.5 * unit(random);
        break;
      }
      default: {  // warm blobs on a gradient
        scene.name = "thermal";
        for (int y = 0; y < height; ++y)
          for (int x = 0; x < width; ++x) at(x, y) = 0.2 + 0.2 * double(y) / height;
        for (int k = 0; k < 3; ++k) {
          const double cx = unit(random) * width, cy = unit(random) * height;
          const double rx = width * (0.04 + 0.05 * unit(random)), ry = rx * (1.8 + unit(random));
          for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
              const double d = std::pow((x - cx) / rx, 2) + std::pow((y - cy) / ry, 2);
              at(x, y) = std::max(at(x, y), 0.9 * std::exp(-d * d));
            }
        }
      }
    }
    scenes.push_back(std::move(scene));
  }
  return scenes;
}

}  // namespace lwir::recon
