#pragma once
// Mask designs compared at any camera scale from columns of F on demand (docs/studies.md):
//  - optics per incidence angle, from one column each: the power on the sensor cells where the
//    mask's elements put their focal spots (or shadows) for that direction, the diffuse
//    background between them, the modulation depth (spot - background) and the fraction of the
//    column's power in the spots;
//  - the optics-limited MTF per angle: the `mtf` stage's slanted edge confined to the patch of
//    directions P it is measured on (dark elsewhere), y = F_P x_P + noise, reconstructed by
//    Tikhonov on the columns of P alone. The decoder knows the scene is dark outside P (an
//    oracle support): generous to every design alike, it measures what the optics pass, not what
//    a practical decoder recovers.
#include <cstdint>
#include <string>
#include <vector>

#include "common/analysis/mtf_study.h"
#include "common/config/config_node.h"

namespace lwir::analysis {

// The `design_study` section.
struct DesignStudyConfig {
  std::vector<std::string> runs;  // run configs, one per design (brought up to fzp-mask)
  std::string artifacts_root = "artifacts";
  std::vector<double> angles_deg = {0, 6, 12, 18, 24, 30, 36, 42};  // optics metrics
  std::vector<std::string> directions = {"horizontal", "diagonal"};
  std::vector<double> mtf_angles_deg = {0, 12, 24, 36, 42};
  int full_scale_stride = 10;  // full-scale signal from every k-th direction in x and y
  // Validation: also measure each run's full-F F* and U* on the same bounded targets (needs the
  // run's F.h5, Fstar.h5 and ustar.h5).
  bool compare_full_f = false;
  // The noise of every design's simulated measurements: 0 (the default) noise.relative_sigma
  // times each design's own full-scale signal, so a mask that passes more light gets more noise;
  // > 0 this sigma for every design (in F's units: a unit normal plane wave on one cell), as for
  // a camera whose noise does not grow with the light (read- or Johnson-noise limited).
  double absolute_sigma = 0;
  // The paper's claims (as mtf_compare).
  double uniformity_max_over_min = 1.5;
  double large_angle_deg = 30;
  double max_relative_spread = 0.2;
};
DesignStudyConfig parse_design_study_config(config::ConfigNode& node);

// Where an incidence angle points on the direction grid (polar angle, azimuth 0 or 45 degrees).
struct GridPoint {
  double angle_deg = 0;
  std::string direction;
  double centre_x = 0, centre_y = 0;  // fractional cell of the direction grid
  bool inside = false;                // the nearest cell lies on the grid
  std::uint64_t nearest = 0;          // j = iy * r + ix of the nearest cell
  double degrees_per_cell = 0;        // angular width of a cell along x there
};
GridPoint grid_point(double angle_deg, const std::string& direction, int width, int height,
                     double tangent_step_x, double tangent_step_y);

// Optics metrics of one column, [cells] for direction tangents (tx, ty): `spots` lists the
// sensor cells predicted to hold a focal spot.
struct ColumnOptics {
  int spots = 0;
  double spot_power = 0;     // mean over the spot cells
  double background = 0;     // median over the cells away from every spot (and its 8 neighbours)
  double modulation = 0;     // spot_power - background
  double spot_fraction = 0;  // sum over the spot cells / sum over all cells
};
ColumnOptics column_optics(const std::vector<float>& column, int width, int height,
                           const std::vector<std::uint64_t>& spot_cells);

// The sensor cells where elements with design focus (fx, fy) and axis tangents (ax, ay) put the
// light of direction tangents (tx, ty): f + z (t - a), the chief ray of each element moved with
// the direction; cells off the sensor are dropped, a cell hit twice counts once.
std::vector<std::uint64_t> predicted_spot_cells(const std::vector<double>& focus_um,
                                                const std::vector<double>& axis,
                                                double mask_distance_um, double cell_pitch_um,
                                                int width, int height, double tx, double ty);

// Tikhonov on a patch's columns: x = (F_P^T F_P + mu I)^-1 F_P^T y, mu chosen by the tikhonov
// stage's rule (mean relative error of test scenes through F_P with noise, over the configured
// sweep), all in the eigenbasis of the Gram matrix.
class PatchTikhonov {
 public:
  // `columns` [|P|][cells] direction-major (an optics::ColumnSet's layout).
  PatchTikhonov(const std::vector<float>& columns, std::size_t cells, std::size_t patch_size);
  std::size_t size() const { return size_; }
  double largest_singular_value() const;
  // Chooses mu (stored) from `scenes` ([|P|] each) and returns the mean relative errors of the
  // sweep `mu_relative` (times s_max^2).
  std::vector<double> choose_mu(const std::vector<std::vector<double>>& scenes, double noise_sigma,
                                std::uint64_t seed, const std::vector<double>& mu_relative);
  double mu() const { return mu_; }
  // y [cells] -> x [|P|].
  std::vector<double> reconstruct(const std::vector<double>& y) const;
  // F_P x for x [|P|].
  std::vector<double> forward(const std::vector<double>& x) const;
  // The standard deviation of element `element` of the reconstruction of white noise of
  // standard deviation `sigma` on every cell, exactly: x = V diag(1 / (s^2 + mu)) V^T F_P^T e,
  // so cov x = sigma^2 V diag(s^2 / (s^2 + mu)^2) V^T (the patch decoder's NETD in scene units).
  double noise_std(std::size_t element, double sigma) const;

 private:
  std::size_t cells_, size_;
  const std::vector<float>& columns_;
  std::vector<double> eigenvalues_;   // s^2, ascending
  std::vector<double> eigenvectors_;  // [|P|][|P|] column k = eigenvector k
  double mu_ = 0;
};

// The full-scale signal (max over sensor cells of F times a scene of ones), estimated from the
// columns of every `stride`-th direction: each sampled column stands for its stride x stride
// block; the estimate is the mean row sum (the max needs all columns; docs/studies.md gives its
// ratio to the exact max on cameras whose whole F exists).
double estimated_full_scale_signal(const std::vector<float>& sampled_columns, std::size_t cells,
                                   std::size_t sampled, std::size_t directions);

// One sensor cell's response to a uniform scene ((F 1) at `cell`), estimated from the same
// sampled columns: each stands for directions / sampled directions (exact at stride 1).
double estimated_cell_response(const std::vector<float>& sampled_columns, std::size_t cells,
                               std::size_t sampled, std::size_t directions, std::size_t cell);

// The directions every `stride`-th in x and y, starting half a stride in.
std::vector<std::uint64_t> strided_directions(int width, int height, int stride);

}  // namespace lwir::analysis
