// Benchmark of kirchhoff-sim on the paper's camera (q = 107, 127 x 91 cells, 3.2 mm, 1 um mask
// raster, the paper config's spectrum). Baseline in the same run: one bare single-threaded FFTW
// inverse 2-D transform of each wavelength's full grid, the floor of the method. Reports seconds
// per (direction, wavelength), the ratio to that floor, the 2-core throughput over a spread of
// directions and the projected wall time of the whole matrix.
//   lwir-bench-kirchhoff-sim [directions=24]
#include <fmt/format.h>
#include <sys/resource.h>

#include <chrono>
#include <complex>

#include "common/fft/fft.h"
#include "common/optics/imaging_matrix.h"
#include "common/optics/mask_design.h"
#include "common/ura/coded_aperture.h"

using namespace lwir;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}
}  // namespace

int main(int argc, char** argv) {
  setenv("LWIR_PROGRESS", "off", 0);
  const int sample_directions = argc > 1 ? std::atoi(argv[1]) : 24;
  const auto aperture = ura::singer_ura(107, 127, 91);
  optics::GeometryConfig geometry_config;
  geometry_config.mask_distance_um = 3200;
  const optics::CameraGeometry geometry(geometry_config, 127, 91);
  auto start = Clock::now();
  const auto design = optics::design_mask(aperture, geometry, optics::MaskConfig{});
  optics::MaskRaster raster;
  raster.width_px = design.width_px;
  raster.height_px = design.height_px;
  raster.pitch_um = design.pitch_um;
  raster.transmission = design.transmission;
  fmt::print("mask design: {:.1f} s\n", since(start));

  optics::SpectrumConfig spectrum;  // 8-14 um, 5 nodes, 309 K, cavity response
  const auto plan = optics::plan_simulation(geometry, optics::SimulationConfig{},
                                            optics::spectral_nodes(spectrum));
  start = Clock::now();
  const optics::KirchhoffSimulator simulator(geometry, raster, plan);
  fmt::print("mask spectrum and tables: {:.1f} s; period {:.2f} x {:.2f} mm\n", since(start),
             plan.period_x_um / 1000, plan.period_y_um / 1000);

  // Per wavelength: bare FFT floor vs one simulated (direction, wavelength), single thread.
  fft::set_threads(1);
  auto workspace = simulator.make_workspace();
  double total_per_direction = 0, total_floor = 0;
  for (std::size_t w = 0; w < plan.wavelengths_um.size(); ++w) {
    const int mx = plan.period_cells_x * 3 * plan.samples_per_pixel[w];
    const int my = plan.period_cells_y * 3 * plan.samples_per_pixel[w];
    fft::ComplexFft2d<float> bare(my, mx);
    std::vector<std::complex<float>> data(std::size_t(mx) * my, {1.0f, 0.0f});
    bare.inverse(data.data(), data.data());  // warm up
    start = Clock::now();
    constexpr int kRepeats = 2;
    for (int i = 0; i < kRepeats; ++i) bare.inverse(data.data(), data.data());
    const double floor_s = since(start) / kRepeats;
    simulator.cell_powers(0.3, 0.2, w, *workspace);  // warm up
    start = Clock::now();
    for (int i = 0; i < kRepeats; ++i) simulator.cell_powers(0.1 * i, -0.2, w, *workspace);
    const double simulated_s = since(start) / kRepeats;
    fmt::print(
        "  lambda {:6.3f} um, grid {}x{}: bare inverse FFT {:.3f} s, (direction, "
        "wavelength) {:.3f} s, ratio {:.2f}\n",
        plan.wavelengths_um[w], mx, my, floor_s, simulated_s, simulated_s / floor_s);
    total_per_direction += simulated_s;
    total_floor += floor_s;
  }
  fmt::print(
      "one direction, all {} wavelengths, one thread: {:.2f} s (floor {:.2f} s, ratio "
      "{:.2f})\n",
      plan.wavelengths_um.size(), total_per_direction, total_floor,
      total_per_direction / total_floor);

  // Throughput on all cores over directions spread across the grid (columns as the stage does),
  // with FFTW's estimated plans (the baseline, the code before measured plans) and with measured
  // ones (the stage's default), in this same run.
  const auto throughput = [&](const optics::KirchhoffSimulator& sim) {
    optics::ColumnSet set;
    set.cells = 127 * 91;
    for (int k = 0; k < sample_directions; ++k)
      set.directions.push_back(std::uint64_t(k) * (set.cells - 1) /
                               std::max(1, sample_directions - 1));
    set.columns.assign(set.directions.size() * set.cells, 0.0f);
    set.done.assign(set.directions.size(), 0);
    const auto begin = Clock::now();
    optics::compute_columns(sim, geometry, true, optics::CheckpointPolicy{}, set);
    return since(begin) / sample_directions;
  };
  fft::set_threads(0);
  const double per_direction = throughput(simulator);
  double estimated_per_direction = 0;
  {
    const optics::KirchhoffSimulator estimated(geometry, raster, plan, optics::FieldWeighting::flux,
                                               fft::Planning::estimate);
    estimated_per_direction = throughput(estimated);
  }
  fmt::print(
      "{} directions on all cores: {:.2f} s per direction with measured plans, {:.2f} s with "
      "estimated plans (ratio {:.2f})\n",
      sample_directions, per_direction, estimated_per_direction,
      per_direction / estimated_per_direction);
  const double projected = per_direction * 127 * 91;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  fmt::print(
      "projected whole paper F (11557 directions): {:.2f} h; the paper's week is {:.0f}x "
      "longer\n",
      projected / 3600, 7 * 24 * 3600 / projected);
  fmt::print("peak resident memory: {:.2f} GiB (target: under 8)\n",
             double(usage.ru_maxrss) / (1024.0 * 1024.0));
  return 0;
}
