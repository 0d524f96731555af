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

namespace lwir::recon {
namespace {

// White noise blurred by a cyclic Gaussian of `sigma` cells (separable), scaled to [0, 1].
std::vector<double> smooth_field(int width, int height, double sigma, std::mt19937_64& random) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const std::size_t n = std::size_t(width) * height;
  std::vector<double> field(n), blurred(n, 0.0);
  for (auto& value : field) value = normal(random);
  const int radius = int(std::ceil(3 * sigma));
  std::vector<double> kernel(2 * std::size_t(radius) + 1);
  for (int d = -radius; d <= radius; ++d)
    kernel[std::size_t(d + radius)] = std::exp(-0.5 * d * d / (sigma * sigma));
  const auto wrap = [](int value, int size) { return ((value % size) + size) % size; };
  for (int y = 0; y < height; ++y)  // along x
    for (int x = 0; x < width; ++x)
      for (int d = -radius; d <= radius; ++d)
        blurred[std::size_t(y) * width + x] +=
            kernel[std::size_t(d + radius)] * field[std::size_t(y) * width + wrap(x + d, width)];
  std::fill(field.begin(), field.end(), 0.0);
  for (int y = 0; y < height; ++y)  // along y
    for (int x = 0; x < width; ++x)
      for (int d = -radius; d <= radius; ++d)
        field[std::size_t(y) * width + x] +=
            kernel[std::size_t(d + radius)] * blurred[std::size_t(wrap(y + d, height)) * width + x];
  const auto [low, high] = std::minmax_element(field.begin(), field.end());
  const double lowest = *low, range = std::max(*high - *low, 1e-12);
  for (auto& value : field) value = (value - lowest) / range;
  return field;
}

}  // namespace

std::vector<Scene> make_training_scenes(int width, int height, int count, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> blur(0.7, 4.0);
  auto kinds = make_scenes(width, height, count / 2, seed ^ 0x5eed5eedULL);
  std::vector<Scene> scenes;
  for (int index = 0; index < count; ++index) {
    if (index % 2 == 1) {
      scenes.push_back(std::move(kinds[std::size_t(index / 2)]));
      continue;
    }
    scenes.push_back({"smooth", smooth_field(width, height, blur(random), random)});
  }
  return scenes;
}

std::vector<double> lace_target(int width, int height) {
  std::vector<double> image(std::size_t(width) * height, 0.85);  // the hot background
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      // A net of diagonal threads and rings, two cells apart: the curtain of the paper's test.
      const bool thread = (x + y) % 5 == 0 || (x - y + 1000) % 7 == 0;
      const double ring = std::fmod(std::hypot(x - 0.5 * width, y - 0.5 * height), 6.0);
      if (thread || ring < 1.0) image[std::size_t(y) * width + x] = 0.3;
    }
  return image;
}

}  // namespace lwir::recon
