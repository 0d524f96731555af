#include "common/kaist/synth_crops.h"

#include <cblas.h>

#include <random>

#include "common/kaist/crop_images.h"

namespace lwir::kaist {

std::uint64_t crop_noise_seed(std::uint64_t seed, const FrameId& id, int crop) {
  return seed * 0x9E3779B97F4A7C15ull ^ (std::uint64_t(id.set) << 40) ^
         (std::uint64_t(id.video) << 24) ^ (std::uint64_t(id.frame) << 4) ^ std::uint64_t(crop);
}

std::vector<CropResult> synthesize_crops(const std::vector<CropJob>& jobs,
                                         const SynthOptics& optics) {
  const auto& camera = optics.measurement;
  const int width = camera.width(), height = camera.height();
  const std::size_t n = camera.size(), count = jobs.size();
  std::vector<CropResult> results(count);
  if (count == 0) return results;
  std::vector<float> scenes(count * n), sensors(count * n), decoded(count * n);
#pragma omp parallel for schedule(dynamic)
  for (std::ptrdiff_t c = 0; c < std::ptrdiff_t(count); ++c) {
    const auto& job = jobs[std::size_t(c)];
    auto& result = results[std::size_t(c)];
    const auto lwir = crop_channel(*job.lwir, 0, job.region, width, height);
    result.lwir.assign(lwir.begin(), lwir.end());
    auto* scene = scenes.data() + std::size_t(c) * n;
    for (std::size_t p = 0; p < n; ++p)
      scene[p] =
          optics.lwir_kelvin ? float(optics.lwir_kelvin->scene_of_grey(lwir[p])) : float(lwir[p]);
    result.visible_rgb.resize(n * 3);
    for (int channel = 0; channel < 3; ++channel) {
      const auto values = crop_channel(*job.visible, channel, job.region, width, height);
      for (std::size_t p = 0; p < n; ++p)
        result.visible_rgb[p * 3 + std::size_t(channel)] = float(values[p]);
    }
  }
  // Y = X F^T (row-major: a crop per row), i.e. y = F x for every crop, by OpenBLAS sgemm.
  const int size = int(n);
  cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, int(count), size, size, 1.0f, scenes.data(),
              size, camera.f().data(), size, 0.0f, sensors.data(), size);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t c = 0; c < std::ptrdiff_t(count); ++c) {
    const auto& job = jobs[std::size_t(c)];
    camera.add_noise(sensors.data() + std::size_t(c) * n,
                     crop_noise_seed(camera.seed(), job.id, job.index));
  }
  optics.ustar->apply(sensors.data(), decoded.data(), int(count));
  for (std::size_t c = 0; c < count; ++c)
    results[c].lensless.assign(decoded.begin() + std::ptrdiff_t(c * n),
                               decoded.begin() + std::ptrdiff_t((c + 1) * n));
  if (optics.fstar) {
    optics.fstar->apply(sensors.data(), decoded.data(), int(count));
    for (std::size_t c = 0; c < count; ++c)
      results[c].lensless_fstar.assign(decoded.begin() + std::ptrdiff_t(c * n),
                                       decoded.begin() + std::ptrdiff_t((c + 1) * n));
  }
  return results;
}

}  // namespace lwir::kaist
