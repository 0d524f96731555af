#include "common/analysis/design_study.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "common/core/errors.h"

namespace lwir::analysis {

DesignStudyConfig parse_design_study_config(config::ConfigNode& node) {
  DesignStudyConfig config;
  config.runs = node.get_string_array("runs", 1, 16);
  config.artifacts_root = node.get_string("artifacts_root", {}, "artifacts");
  if (node.has("angles_deg")) config.angles_deg = node.get_number_array("angles_deg", 0, 80, 1, 64);
  if (node.has("directions")) config.directions = parse_azimuths(node, "directions");
  if (node.has("mtf_angles_deg"))
    config.mtf_angles_deg = node.get_number_array("mtf_angles_deg", 0, 80, 1, 64);
  config.full_scale_stride = int(node.get_int("full_scale_stride", 1, 1000, 10));
  config.compare_full_f = node.get_bool("compare_full_f", false);
  // Read only when given, so that the slices of the studies without it stay what they were.
  if (node.has("absolute_sigma")) config.absolute_sigma = node.get_number("absolute_sigma", 0, 1e9);
  config.uniformity_max_over_min = node.get_number("uniformity_max_over_min", 1, 100, 1.5);
  config.large_angle_deg = node.get_number("large_angle_deg", 0, 80, 30);
  config.max_relative_spread = node.get_number("max_relative_spread", 0, 10, 0.2);
  node.finish();
  return config;
}

GridPoint grid_point(double angle_deg, const std::string& direction, int width, int height,
                     double tangent_step_x, double tangent_step_y) {
  GridPoint point;
  point.angle_deg = angle_deg;
  point.direction = direction;
  const bool diagonal = direction == "diagonal";
  const double tangent = std::tan(angle_deg * std::numbers::pi / 180);
  const double tx = diagonal ? tangent / std::sqrt(2.0) : tangent;
  const double ty = diagonal ? tangent / std::sqrt(2.0) : 0.0;
  point.centre_x = 0.5 * (width - 1) + tx / tangent_step_x;
  point.centre_y = 0.5 * (height - 1) + ty / tangent_step_y;
  const long ix = std::lround(point.centre_x), iy = std::lround(point.centre_y);
  point.inside = ix >= 0 && ix < width && iy >= 0 && iy < height;
  point.nearest = point.inside ? std::uint64_t(iy) * std::uint64_t(width) + std::uint64_t(ix) : 0;
  // Angle between the directions half a cell either side along x.
  const double t0 = tx - 0.5 * tangent_step_x, t1 = tx + 0.5 * tangent_step_x;
  const double dot = t0 * t1 + ty * ty + 1;
  const double norms = std::sqrt((t0 * t0 + ty * ty + 1) * (t1 * t1 + ty * ty + 1));
  point.degrees_per_cell = std::acos(std::clamp(dot / norms, -1.0, 1.0)) * 180 / std::numbers::pi;
  return point;
}

std::vector<std::uint64_t> predicted_spot_cells(const std::vector<double>& focus_um,
                                                const std::vector<double>& axis,
                                                double mask_distance_um, double cell_pitch_um,
                                                int width, int height, double tx, double ty) {
  std::set<std::uint64_t> cells;
  const std::size_t elements = focus_um.size() / 2;
  for (std::size_t e = 0; e < elements; ++e) {
    const double az = axis[3 * e + 2];
    if (!(az > 0)) continue;
    const double ax = axis[3 * e] / az, ay = axis[3 * e + 1] / az;
    const double x = focus_um[2 * e] + mask_distance_um * (tx - ax);
    const double y = focus_um[2 * e + 1] + mask_distance_um * (ty - ay);
    const double px = std::floor(x / cell_pitch_um + 0.5 * width);
    const double py = std::floor(y / cell_pitch_um + 0.5 * height);
    if (px < 0 || px >= width || py < 0 || py >= height) continue;
    cells.insert(std::uint64_t(py) * std::uint64_t(width) + std::uint64_t(px));
  }
  return {cells.begin(), cells.end()};
}

ColumnOptics column_optics(const std::vector<float>& column, int width, int height,
                           const std::vector<std::uint64_t>& spot_cells) {
  ColumnOptics optics;
  const std::size_t n = std::size_t(width) * height;
  std::vector<std::uint8_t> near(n, 0);
  double spot_sum = 0, total = 0;
  for (auto cell : spot_cells) {
    spot_sum += column[cell];
    const int px = int(cell % std::uint64_t(width)), py = int(cell / std::uint64_t(width));
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = px + dx, y = py + dy;
        if (x >= 0 && x < width && y >= 0 && y < height) near[std::size_t(y) * width + x] = 1;
      }
  }
  std::vector<double> away;
  for (std::size_t p = 0; p < n; ++p) {
    total += column[p];
    if (!near[p]) away.push_back(column[p]);
  }
  optics.spots = int(spot_cells.size());
  optics.spot_power = spot_cells.empty() ? 0 : spot_sum / double(spot_cells.size());
  if (!away.empty()) {
    auto middle = away.begin() + std::ptrdiff_t(away.size() / 2);
    std::nth_element(away.begin(), middle, away.end());
    optics.background = *middle;
  }
  optics.modulation = optics.spot_power - optics.background;
  optics.spot_fraction = total > 0 ? spot_sum / total : 0;
  return optics;
}

PatchTikhonov::PatchTikhonov(const std::vector<float>& columns, std::size_t cells,
                             std::size_t patch_size)
    : cells_(cells), size_(patch_size), columns_(columns) {
  if (columns.size() != cells * patch_size)
    throw InternalError("PatchTikhonov: columns do not match cells x patch size");
  const Eigen::Map<const Eigen::MatrixXf> f(columns.data(), Eigen::Index(cells),
                                            Eigen::Index(patch_size));
  const Eigen::MatrixXd fd = f.cast<double>();
  const Eigen::MatrixXd gram = fd.transpose() * fd;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(gram);
  if (solver.info() != Eigen::Success)
    throw RuntimeError("PatchTikhonov: eigendecomposition failed");
  eigenvalues_.assign(solver.eigenvalues().data(), solver.eigenvalues().data() + patch_size);
  for (auto& value : eigenvalues_) value = std::max(0.0, value);
  eigenvectors_.assign(solver.eigenvectors().data(),
                       solver.eigenvectors().data() + patch_size * patch_size);
}

double PatchTikhonov::largest_singular_value() const {
  return std::sqrt(eigenvalues_.back());
}

std::vector<double> PatchTikhonov::forward(const std::vector<double>& x) const {
  std::vector<double> y(cells_, 0.0);
  for (std::size_t k = 0; k < size_; ++k) {
    if (x[k] == 0) continue;
    const float* column = columns_.data() + k * cells_;
    for (std::size_t p = 0; p < cells_; ++p) y[p] += double(column[p]) * x[k];
  }
  return y;
}

namespace {

// F_P^T y, [|P|].
std::vector<double> adjoint(const std::vector<float>& columns, std::size_t cells, std::size_t size,
                            const std::vector<double>& y) {
  std::vector<double> b(size, 0.0);
  for (std::size_t k = 0; k < size; ++k) {
    const float* column = columns.data() + k * cells;
    double sum = 0;
    for (std::size_t p = 0; p < cells; ++p) sum += double(column[p]) * y[p];
    b[k] = sum;
  }
  return b;
}

// V^T v and V c for V [|P|][|P|] stored column-major (eigenvector k = column k).
std::vector<double> to_eigenbasis(const std::vector<double>& v, const std::vector<double>& basis,
                                  std::size_t size) {
  std::vector<double> c(size, 0.0);
  for (std::size_t k = 0; k < size; ++k) {
    const double* vector = basis.data() + k * size;
    double sum = 0;
    for (std::size_t i = 0; i < size; ++i) sum += vector[i] * v[i];
    c[k] = sum;
  }
  return c;
}
std::vector<double> from_eigenbasis(const std::vector<double>& c, const std::vector<double>& basis,
                                    std::size_t size) {
  std::vector<double> v(size, 0.0);
  for (std::size_t k = 0; k < size; ++k) {
    const double* vector = basis.data() + k * size;
    for (std::size_t i = 0; i < size; ++i) v[i] += vector[i] * c[k];
  }
  return v;
}

}  // namespace

std::vector<double> PatchTikhonov::choose_mu(const std::vector<std::vector<double>>& scenes,
                                             double noise_sigma, std::uint64_t seed,
                                             const std::vector<double>& mu_relative) {
  const double s2_max = eigenvalues_.back();
  // Per scene: c = V^T x and b = V^T F_P^T e; then x_hat in the eigenbasis is
  // (lambda c + b) / (lambda + mu) for every mu at O(|P|).
  std::vector<std::vector<double>> c_all, b_all;
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0.0, noise_sigma);
  for (const auto& scene : scenes) {
    std::vector<double> noise(cells_);
    for (auto& value : noise) value = normal(random);
    c_all.push_back(to_eigenbasis(scene, eigenvectors_, size_));
    b_all.push_back(to_eigenbasis(adjoint(columns_, cells_, size_, noise), eigenvectors_, size_));
  }
  std::vector<double> errors;
  double best = std::numeric_limits<double>::infinity();
  for (double relative : mu_relative) {
    const double mu = relative * s2_max;
    double mean = 0;
    for (std::size_t t = 0; t < scenes.size(); ++t) {
      double error = 0, norm = 0;
      for (std::size_t k = 0; k < size_; ++k) {
        const double lambda = eigenvalues_[k];
        const double estimate = (lambda * c_all[t][k] + b_all[t][k]) / (lambda + mu);
        error += (estimate - c_all[t][k]) * (estimate - c_all[t][k]);
        norm += c_all[t][k] * c_all[t][k];
      }
      mean += norm > 0 ? error / norm : 0;
    }
    mean /= double(std::max<std::size_t>(1, scenes.size()));
    errors.push_back(mean);
    if (mean < best) {
      best = mean;
      mu_ = mu;
    }
  }
  return errors;
}

std::vector<double> PatchTikhonov::reconstruct(const std::vector<double>& y) const {
  auto c = to_eigenbasis(adjoint(columns_, cells_, size_, y), eigenvectors_, size_);
  for (std::size_t k = 0; k < size_; ++k) c[k] /= eigenvalues_[k] + mu_;
  return from_eigenbasis(c, eigenvectors_, size_);
}

double PatchTikhonov::noise_std(std::size_t element, double sigma) const {
  double variance = 0;
  for (std::size_t k = 0; k < size_; ++k) {
    const double v = eigenvectors_[k * size_ + element], lambda = eigenvalues_[k];
    variance += v * v * lambda / ((lambda + mu_) * (lambda + mu_));
  }
  return sigma * std::sqrt(variance);
}

double estimated_cell_response(const std::vector<float>& sampled_columns, std::size_t cells,
                               std::size_t sampled, std::size_t directions, std::size_t cell) {
  double total = 0;
  for (std::size_t k = 0; k < sampled; ++k) total += sampled_columns[k * cells + cell];
  return total * double(directions) / double(sampled);
}

double estimated_full_scale_signal(const std::vector<float>& sampled_columns, std::size_t cells,
                                   std::size_t sampled, std::size_t directions) {
  double total = 0;
  for (std::size_t i = 0; i < sampled * cells; ++i) total += sampled_columns[i];
  return total * double(directions) / double(sampled) / double(cells);
}

std::vector<std::uint64_t> strided_directions(int width, int height, int stride) {
  std::vector<std::uint64_t> directions;
  for (int iy = stride / 2; iy < height; iy += stride)
    for (int ix = stride / 2; ix < width; ix += stride)
      directions.push_back(std::uint64_t(iy) * std::uint64_t(width) + std::uint64_t(ix));
  return directions;
}

}  // namespace lwir::analysis
