#include "common/analysis/psf_mtf.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/core/errors.h"

namespace lwir::analysis {
namespace {

struct Window {
  int x0 = 0, y0 = 0, width = 0, height = 0;
};

// The patch and every direction within the PSF radius of it, clipped to the grid.
Window window_of(const PsfCamera& camera, const MtfPoint& point, int radius) {
  Window window;
  window.x0 = std::max(0, point.patch_x0 - radius);
  window.y0 = std::max(0, point.patch_y0 - radius);
  window.width = std::min(camera.width, point.patch_x0 + point.patch_width + radius) - window.x0;
  window.height = std::min(camera.height, point.patch_y0 + point.patch_height + radius) - window.y0;
  return window;
}

// The PSF samples of a window along one axis: grid directions spread evenly over it, the first
// and last at its ends (its centre for 1).
struct SampleAxis {
  std::vector<int> positions;  // window coordinates of the sample directions, increasing
  // The samples either side of x and the weight of the upper one (linear interpolation; constant
  // beyond the outer samples).
  struct Bracket {
    std::size_t low = 0, high = 0;
    double weight_high = 0;
  };
  Bracket bracket(int x) const {
    if (x <= positions.front()) return {0, 0, 0};
    for (std::size_t k = 1; k < positions.size(); ++k)
      if (x <= positions[k])
        return {k - 1, k, double(x - positions[k - 1]) / double(positions[k] - positions[k - 1])};
    return {positions.size() - 1, positions.size() - 1, 0};
  }
};
SampleAxis sample_axis(int length, int grid) {
  SampleAxis axis;
  // From edge to edge, so that every direction of the window lies between two samples.
  for (int k = 0; k < grid; ++k)
    axis.positions.push_back(grid == 1 ? (length - 1) / 2
                                       : int(std::lround(double(k) * (length - 1) / (grid - 1))));
  return axis;
}

std::vector<std::uint64_t> sample_directions(const PsfCamera& camera, const Window& window,
                                             const SampleAxis& xs, const SampleAxis& ys) {
  std::vector<std::uint64_t> directions;
  for (int y : ys.positions)
    for (int x : xs.positions)
      directions.push_back(std::uint64_t(window.y0 + y) * std::uint64_t(camera.width) +
                           std::uint64_t(window.x0 + x));
  return directions;
}

std::vector<MtfPoint> located_points(const PsfCamera& camera, const MtfStudyConfig& config) {
  std::vector<MtfPoint> points;
  for (const auto& direction : config.directions)
    for (double angle : config.angles_deg)
      points.push_back(locate_mtf_point(camera.width, camera.height, camera.tangent_step_x,
                                        camera.tangent_step_y, angle, direction, config));
  return points;
}

}  // namespace

std::vector<std::uint64_t> psf_directions(const PsfCamera& camera, const MtfStudyConfig& config) {
  std::vector<std::uint64_t> directions;
  for (const auto& point : located_points(camera, config)) {
    if (point.patch_width == 0) continue;
    const auto window = window_of(camera, point, config.psf_radius_cells);
    for (auto j : sample_directions(camera, window, sample_axis(window.width, config.psf_grid),
                                    sample_axis(window.height, config.psf_grid)))
      directions.push_back(j);
  }
  std::sort(directions.begin(), directions.end());
  directions.erase(std::unique(directions.begin(), directions.end()), directions.end());
  return directions;
}

double psf_full_scale_signal(const std::vector<float>& on_axis_column) {
  double sum = 0;
  for (float value : on_axis_column) sum += value;
  return sum;
}

std::vector<MtfPoint> psf_mtf_against_angle(const PsfCamera& camera, const MtfStudyConfig& config) {
  const int w = camera.width, h = camera.height, radius = config.psf_radius_cells;
  const auto needed = psf_directions(camera, config);
  const auto columns = camera.columns(needed);
  if (columns.size() != needed.size())
    throw InternalError("psf_mtf_against_angle: wrong number of columns");
  const auto column_of = [&](std::uint64_t j) -> const std::vector<float>& {
    return columns[std::size_t(std::lower_bound(needed.begin(), needed.end(), j) - needed.begin())];
  };
  const int side = 2 * radius + 1;
  auto points = located_points(camera, config);
  for (std::size_t k = 0; k < points.size(); ++k) {
    auto& point = points[k];
    if (point.patch_width == 0) continue;
    const std::size_t d = k / config.angles_deg.size(), a = k % config.angles_deg.size();
    const auto window = window_of(camera, point, radius);
    const int ww = window.width, wh = window.height;
    const auto xs = sample_axis(ww, config.psf_grid), ys = sample_axis(wh, config.psf_grid);
    const auto samples = sample_directions(camera, window, xs, ys);
    // Each sample's PSF k(dx, dy) = F[(cx + dx, cy + dy)][j] within the radius; NaN where that
    // cell lies off the sensor (unknown, not dark: the interpolation below skips it).
    std::vector<std::vector<float>> psfs;
    for (auto j : samples) {
      const auto& column = column_of(j);
      const int cx = int(j % std::uint64_t(w)), cy = int(j / std::uint64_t(w));
      std::vector<float> psf(std::size_t(side) * side, std::nanf(""));
      for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
          const int x = cx + dx, y = cy + dy;
          if (x < 0 || y < 0 || x >= w || y >= h) continue;
          psf[std::size_t(dy + radius) * side + std::size_t(dx + radius)] =
              column[std::size_t(y) * w + x];
        }
      psfs.push_back(std::move(psf));
    }
    // F of the window: direction (jx, jy) spreads by the PSF interpolated bilinearly between
    // the samples around it (the PSF and the image's local distortion vary smoothly).
    const std::size_t wn = std::size_t(ww) * wh;
    // The window's F is dense: wn^2 floats (30 MB for the paper lens camera's 49 x 56 windows).
    if (wn > 16384)
      throw ConfigError(fmt::format(
          "lens-mtf: a {}x{}-cell window (patch and PSF radius {}) would need a {:.1f} GiB "
          "matrix; lower mtf.psf_radius_cells or the patch",
          ww, wh, radius, double(wn) * double(wn) * 4 / double(1ull << 30)));
    std::vector<float> f(wn * wn, 0.0f);
    std::vector<float> psf(std::size_t(side) * side);
    for (int jy = 0; jy < wh; ++jy)
      for (int jx = 0; jx < ww; ++jx) {
        const auto bx = xs.bracket(jx), by = ys.bracket(jy);
        const std::size_t across = xs.positions.size();
        const std::pair<std::size_t, double> corners[4] = {
            {by.low * across + bx.low, (1 - by.weight_high) * (1 - bx.weight_high)},
            {by.low * across + bx.high, (1 - by.weight_high) * bx.weight_high},
            {by.high * across + bx.low, by.weight_high * (1 - bx.weight_high)},
            {by.high * across + bx.high, by.weight_high * bx.weight_high}};
        // Per offset, the weights of the samples that saw that offset, renormalised.
        for (std::size_t i = 0; i < psf.size(); ++i) {
          double sum = 0, weights = 0;
          for (const auto& [sample, weight] : corners)
            if (weight > 0 && !std::isnan(psfs[sample][i])) {
              sum += weight * psfs[sample][i];
              weights += weight;
            }
          psf[i] = weights > 0 ? float(sum / weights) : 0.0f;
        }
        const std::size_t j = std::size_t(jy) * ww + jx;
        for (int dy = -radius; dy <= radius; ++dy)
          for (int dx = -radius; dx <= radius; ++dx) {
            const int px = jx + dx, py = jy + dy;
            if (px < 0 || py < 0 || px >= ww || py >= wh) continue;
            f[(std::size_t(py) * ww + px) * wn + j] =
                psf[std::size_t(dy + radius) * side + std::size_t(dx + radius)];
          }
      }
    // The direct decoder's flat field F 1: exact on the patch, whose cells every direction that
    // lights them is in the window.
    const auto flat = recon::flat_response(f, wn);
    const auto decoder = recon::Reconstructor::direct(flat, 1);
    MtfCamera local_camera{recon::SimulatedCamera(f, ww, wh, camera.noise_sigma, camera.seed),
                           camera.tangent_step_x, camera.tangent_step_y, &decoder};
    MtfPoint local = point;
    local.centre_x -= window.x0;
    local.centre_y -= window.y0;
    local.patch_x0 -= window.x0;
    local.patch_y0 -= window.y0;
    measure_mtf_point(local_camera, mtf_noise_stream(camera.seed, d, a), config, local);
    point.status = local.status;
    point.reason = local.reason;
    point.curve = local.curve;
    point.mtf50_std = local.mtf50_std;
    point.reconstruction.assign(std::size_t(w) * h, float(config.cold_level));
    if (!local.reconstruction.empty())
      for (int y = 0; y < wh; ++y)
        std::copy_n(local.reconstruction.begin() + std::ptrdiff_t(y) * ww, ww,
                    point.reconstruction.begin() + std::ptrdiff_t(y + window.y0) * w + window.x0);
  }
  return points;
}

}  // namespace lwir::analysis
