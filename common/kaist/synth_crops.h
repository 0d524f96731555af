#pragma once
// The per-crop work of kaist-synth (paper section 5.2), for a batch of crops at once: visible and
// LWIR crops resized to r x s; the LWIR grey value in [0, 1] taken as the scene radiance of each
// direction; y = F x as one matrix product over the batch; Gaussian noise with a deterministic
// per-crop seed; x^ = U* y (and optionally F* y).
#include <cstdint>
#include <vector>

#include "common/io/image_io.h"
#include "common/kaist/crop_annotations.h"
#include "common/kaist/grey_kelvin.h"
#include "common/kaist/kaist_layout.h"
#include "common/recon/measurement.h"
#include "common/recon/reconstructor.h"

namespace lwir::kaist {

struct CropJob {
  const io::Image* visible = nullptr;  // 3+ channels
  const io::Image* lwir = nullptr;     // channel 0 is used
  CropRegion region;
  FrameId id;
  int index = 0;
};

struct CropResult {
  std::vector<float> visible_rgb;     // [s][r][3]
  std::vector<float> lwir;            // [s][r], the scene
  std::vector<float> lensless;        // [s][r], U* y
  std::vector<float> lensless_fstar;  // [s][r], F* y when requested
};

struct SynthOptics {
  recon::SimulatedCamera measurement;  // F, the grid, sigma and the run's seed
  const recon::Reconstructor* ustar = nullptr;
  const recon::Reconstructor* fstar = nullptr;  // optional
  const GreyKelvin* lwir_kelvin = nullptr;      // optional: the grey as temperature
};

std::uint64_t crop_noise_seed(std::uint64_t seed, const FrameId& id, int crop);

// jobs.size() must not exceed the reconstructors' batch.
std::vector<CropResult> synthesize_crops(const std::vector<CropJob>& jobs,
                                         const SynthOptics& optics);

}  // namespace lwir::kaist
