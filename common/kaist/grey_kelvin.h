#pragma once
// KAIST's 8-bit LWIR grey as temperature (issue 36, `kaist_synth.lwir_kelvin`): grey g in [0, 1]
// (8-bit / 255) is taken linear in temperature, T = T0 + g (T1 - T0), and turned into the scene
// value of that temperature by the exact band integral over F's spectrum (optics::SceneKelvin:
// scene values are linear in band radiance). The lensless reconstruction goes back the same way
// for its 8-bit preview, so that it shares the `lwir` crop's grey scale.
#include <vector>

#include "common/optics/radiometry.h"
#include "common/recon/temperature_scores.h"

namespace lwir::kaist {

class GreyKelvin {
 public:
  GreyKelvin(double grey_zero_k, double grey_one_k, const optics::SceneKelvin& scene,
             const optics::SpectrumConfig& spectrum);
  double temperature_of_grey(double grey) const;
  // The scene value of grey g (tabulated at 4,097 grey nodes over [0, 1], linear between:
  // microkelvin; outside [0, 1] extrapolated linearly in temperature from the end nodes).
  double scene_of_grey(double grey) const;
  // The grey of a scene value: its temperature (recon::TemperatureMap) on the grey's scale.
  double grey_of_scene(double value) const;

 private:
  double zero_k_, one_k_;
  std::vector<double> scene_;  // at grey k / (nodes - 1)
  recon::TemperatureMap kelvin_;
};

}  // namespace lwir::kaist
