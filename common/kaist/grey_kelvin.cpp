#include "common/kaist/grey_kelvin.h"

#include <algorithm>

namespace lwir::kaist {

namespace {
constexpr int kNodes = 4097;
}

GreyKelvin::GreyKelvin(double grey_zero_k, double grey_one_k, const optics::SceneKelvin& scene,
                       const optics::SpectrumConfig& spectrum)
    : zero_k_(grey_zero_k), one_k_(grey_one_k), kelvin_(scene, spectrum) {
  scene_.reserve(kNodes);
  for (int k = 0; k < kNodes; ++k)
    scene_.push_back(scene.value_of(spectrum, temperature_of_grey(double(k) / (kNodes - 1))));
}

double GreyKelvin::temperature_of_grey(double grey) const {
  return zero_k_ + grey * (one_k_ - zero_k_);
}

double GreyKelvin::scene_of_grey(double grey) const {
  const double position = grey * (kNodes - 1);
  const auto low = std::size_t(std::clamp(position, 0.0, double(kNodes - 2)));
  const double t = position - double(low);
  return (1 - t) * scene_[low] + t * scene_[low + 1];
}

double GreyKelvin::grey_of_scene(double value) const {
  return (kelvin_.kelvin(value) - zero_k_) / (one_k_ - zero_k_);
}

}  // namespace lwir::kaist
