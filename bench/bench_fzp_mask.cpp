// Benchmark of the fzp-mask designer on the paper's mask (q = 107, 253 x 181 cells of 51 um,
// 3.2 mm, 1 um raster). Baseline, measured in the same run: the same plates rasterised
// first-come, with no overlap sweeps and no equalisation. Prints seconds, the ratio and peak RSS.
#include <fmt/format.h>
#include <sys/resource.h>

#include <chrono>

#include "common/optics/mask_design.h"
#include "common/ura/coded_aperture.h"

using namespace lwir;

namespace {
double seconds_of(const auto& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
double peak_rss_gib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / (1024.0 * 1024.0);
}
}  // namespace

int main() {
  setenv("LWIR_PROGRESS", "off", 0);
  const auto aperture = ura::singer_ura(107, 127, 91);
  optics::GeometryConfig geometry_config;
  geometry_config.mask_distance_um = 3200;
  const optics::CameraGeometry geometry(geometry_config, 127, 91);

  optics::MaskConfig baseline;
  baseline.overlap_sweeps = 0;
  baseline.equalise = false;
  optics::MaskConfig full;  // the paper's design: greedy overlaps, equalisation

  optics::MaskDesign design;
  const double baseline_s =
      seconds_of([&] { design = optics::design_mask(aperture, geometry, baseline); });
  const double full_s = seconds_of([&] { design = optics::design_mask(aperture, geometry, full); });
  fmt::print("fzp-mask, paper mask {}x{} px at 1 um, {} plates\n", design.width_px,
             design.height_px, design.elements.size());
  fmt::print("  baseline (first-come, no equalisation): {:8.2f} s\n", baseline_s);
  fmt::print("  full design:                            {:8.2f} s   ratio {:.2f}\n", full_s,
             full_s / baseline_s);
  fmt::print("  peak resident memory:                   {:8.2f} GiB\n", peak_rss_gib());
  fmt::print("  targets: under 60 s on 2 cores, under 2 GiB\n");
  return 0;
}
