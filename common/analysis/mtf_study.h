#pragma once
// MTF against incidence angle (paper Fig. 7): a hot rectangle with one slanted edge on a cool
// background, the edge through the direction of each incidence angle (horizontal: along x;
// diagonal: along x = y), imaged through F with the sensor noise, reconstructed with the chosen
// decoder (U*, F*, or the direct decoder of a lens camera), and measured by the ISO 12233
// slanted-edge method on a patch of the reconstruction around the edge.
// Each noise draw is measured on its own; the curve is their mean, MTF50 comes with its spread.
#include <cstdint>
#include <string>
#include <vector>

#include "common/analysis/slanted_edge_mtf.h"
#include "common/config/config_node.h"
#include "common/optics/spectrum.h"
#include "common/recon/decoder_kind.h"
#include "common/recon/measurement.h"
#include "common/recon/reconstructor.h"

namespace lwir::analysis {

// The `mtf` section.
struct MtfStudyConfig {
  std::vector<double> angles_deg = {0, 12, 24, 36, 42};
  std::vector<std::string> directions = {"horizontal", "diagonal"};
  double edge_angle_deg = 5;  // off the grid (ISO 12233)
  int patch_rows = 16;        // rows along the edge
  int patch_half_width = 6;   // cells each side of the edge
  int min_side_cells = 3;     // fewer cells inside the field of view on a side: not measured
  // The hot rectangle: from the edge target_width_cells to the right, and target_margin_cells
  // above and below the patch. Small on purpose: a large bright area spreads reconstruction
  // ghosts over the patch.
  int target_width_cells = 12;
  int target_margin_cells = 4;
  double cold_level = 0.2;  // scene radiance, fraction of the full-scale scene
  double hot_level = 0.8;
  // Edges in kelvin (issue 36): a hot rectangle edge_contrasts_k above a background at
  // edge_background_k, each measured in turn, the levels from the scene's kelvin mapping
  // (noise.scene) by the exact band integral. Empty: the scene levels above, unless the noise is
  // the sensor's own (netd) and no scene level is given: then a 5 K and a 1 K edge on 293 K.
  std::vector<double> edge_contrasts_k;
  double edge_background_k = 293;
  bool kelvin_edges_given = false;  // edge_contrasts_k or edge_background_k in the config
  bool scene_levels_given = false;  // cold_level or hot_level in the config
  int repeats = 8;                  // noise draws, each measured
  // Each measured in turn on the same noisy sensor images: "ustar" (the default), "fstar", or
  // "direct" (a lens or pinhole camera: the flat-field-corrected sensor image). Read only when
  // given.
  std::vector<recon::DecoderKind> decoders = {recon::DecoderKind::ustar};
  // lens-mtf: the PSF's half-width in cells, taken from each angle's column (read when given).
  int psf_radius_cells = 16;
  // lens-mtf: PSFs sampled on psf_grid x psf_grid directions across each window (read when given).
  int psf_grid = 7;
};
MtfStudyConfig parse_mtf_config(config::ConfigNode& node);
// A list of "horizontal" (azimuth 0) and "diagonal" (45 degrees) under `key`.
std::vector<std::string> parse_azimuths(config::ConfigNode& node, const std::string& key);

// no_mtf50: every draw measured, but their mean curve does not fall through 0.5 (the noise holds
// it up, or it starts below): the edge is below the noise.
enum class MtfStatus { measured, outside_field_of_view, no_edge, no_mtf50 };
std::string to_string(MtfStatus status);

// One edge target: its contrast in kelvin (0: given in scene levels) and its scene levels.
struct MtfEdge {
  double contrast_k = 0;
  double background_k = 0;
  double cold_level = 0.2, hot_level = 0.8;
  std::string label() const;  // "5 K" or "scene 0.2-0.8"
};
// Whether the edges of `config` under `noise` are in kelvin (and need the camera's spectrum).
bool uses_kelvin_edges(const MtfStudyConfig& config, const recon::NoiseConfig& noise);
// The edges of `config` for a camera of `spectrum` under `noise` (see edge_contrasts_k).
std::vector<MtfEdge> mtf_edges(const MtfStudyConfig& config, const recon::NoiseConfig& noise,
                               const optics::SpectrumConfig& spectrum);
// config with the levels of `edge`.
MtfStudyConfig with_edge(MtfStudyConfig config, const MtfEdge& edge);

struct MtfPoint {
  double angle_deg = 0;
  MtfEdge edge;
  std::string direction;  // "horizontal" or "diagonal"
  recon::DecoderKind decoder = recon::DecoderKind::ustar;
  MtfStatus status = MtfStatus::outside_field_of_view;
  std::string reason;                 // why not measured
  double centre_x = 0, centre_y = 0;  // edge centre on the direction grid, cells
  double degrees_per_cell = 0;        // angular size of one cell along x at the centre
  MtfCurve curve;                     // mean over the noise draws, cycles per cell
  double mtf50_std = 0;               // spread of the per-draw MTF50s, cycles per cell
  // The first noise draw's reconstruction [height][width] and the measured patch on it.
  std::vector<float> reconstruction;
  int patch_x0 = 0, patch_y0 = 0, patch_width = 0, patch_height = 0;
  double mtf50_cycles_per_degree() const {
    return degrees_per_cell > 0 ? curve.mtf50 / degrees_per_cell : 0;
  }
};

struct MtfCamera {
  recon::SimulatedCamera measurement;             // F, the grid, sigma and the seed
  double tangent_step_x = 0, tangent_step_y = 0;  // direction-grid spacing (F.h5 tangents)
  const recon::Reconstructor* decoder = nullptr;  // batch >= 1
};

// The scene [height][width] in [0, 1] of one point: the rectangle's left edge through
// (centre_x, centre_y), tilted by edge_angle_deg, pixel-integrated (8 x 8 samples per cell).
std::vector<double> slanted_square_scene(int width, int height, double centre_x, double centre_y,
                                         const MtfStudyConfig& config);

std::vector<MtfPoint> mtf_against_angle(const MtfCamera& camera, const MtfStudyConfig& config);

// The two halves of it, for cameras whose F is not held whole (analysis/psf_mtf.h).
// Where the edge of (angle, direction) lies on a width x height grid, and its patch; the status
// says outside_field_of_view (with the reason) when the patch does not fit.
MtfPoint locate_mtf_point(int width, int height, double tangent_step_x, double tangent_step_y,
                          double angle_deg, const std::string& direction,
                          const MtfStudyConfig& config);
// Images the slanted target of `point` through the camera, decodes `config.repeats` noise draws
// (streams noise_stream + r) and measures each: sets the status, the mean curve, MTF50's spread
// and the first draw's reconstruction.
void measure_mtf_point(const MtfCamera& camera, std::uint64_t noise_stream,
                       const MtfStudyConfig& config, MtfPoint& point);
// The noise stream of the point of directions[direction] and angles_deg[angle] for a run seed.
std::uint64_t mtf_noise_stream(std::uint64_t seed, std::size_t direction, std::size_t angle);

}  // namespace lwir::analysis
