#pragma once
// One simulated camera, as kirchhoff-sim computes it (paper section 4.4): the nominal direction
// grid, the camera as assembled (its gap change, lateral mask offset and roll from `simulation`),
// the simulation plan, and the Kirchhoff simulator, built on first need with the measured FFT
// plans of this camera's wisdom file beside the run (artifacts/<run>/fftw_wisdom/). The full F,
// `kirchhoff-sim --directions` and every study take their columns from here, so that a column is
// the same bits whichever of them computed it (docs/simulation.md).
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/config/run_config.h"
#include "common/io/artifact.h"
#include "common/optics/camera_geometry.h"
#include "common/optics/imaging_matrix.h"
#include "common/optics/kirchhoff_simulator.h"
#include "common/optics/mask_artifact.h"
#include "common/optics/spectrum.h"

namespace lwir::optics {

struct CameraDescription {
  GeometryConfig geometry;  // the nominal camera: its direction grid
  int cells_x = 0, cells_y = 0;
  SpectrumConfig spectrum;
  SimulationConfig simulation;  // with its assembly errors
  // Canonical JSON of the run config's geometry and spectrum sections (what they hold beyond the
  // parsed values, e.g. keys that default).
  std::string geometry_spectrum_slice;
  std::string mask_data_sha256;  // of the mask.h5 the raster came from
};

// The camera of a run: its geometry, spectrum and simulation sections (parsed for `needed_by`)
// and the grid and data hash of its mask.h5.
CameraDescription describe_camera(config::RunConfig& run, const io::InputArtifact& mask,
                                  const std::string& needed_by);

struct ColumnCounts {
  std::size_t reused = 0, simulated = 0;
};

class CameraSimulation {
 public:
  // `raster`: the designed mask (rolled here by simulation.mask_roll_deg); `run_dir`: where the
  // wisdom and the column cache live. Throws ConfigError when the assembled gap is not positive.
  // `planning`: measure (the fast plans, measured once per camera into its wisdom file: what F
  // and the studies use) or estimate (no measuring and no wisdom, slower transforms: for fits
  // that visit a new camera at every evaluation, calibrate).
  CameraSimulation(CameraDescription camera, const MaskRaster& raster,
                   std::filesystem::path run_dir, fft::Planning planning = fft::Planning::measure);
  ~CameraSimulation();

  const CameraDescription& description() const { return camera_; }
  const CameraGeometry& geometry() const { return nominal_; }
  const SimulationPlan& plan() const { return plan_; }
  std::size_t cells() const { return std::size_t(camera_.cells_x) * camera_.cells_y; }

  // SHA-256 of the FFT wisdom the simulator plans from (measured and saved if absent);
  // "estimate" for a simulation planned without measuring.
  const std::string& wisdom_sha256();
  // Everything a column depends on: camera, assembly errors, mask data, code version, wisdom.
  std::string key();
  const KirchhoffSimulator& simulator();

  // Computes the columns of `set` not yet done, checkpointing by `policy` (the full F, shards).
  void compute(ColumnSet& set, const CheckpointPolicy& policy,
               const std::function<void(std::size_t)>& on_column = {});
  // Columns of `directions` (in that order) from the run's column_cache/, the missing ones
  // simulated in parallel and stored there as each is done (a killed study resumes).
  ColumnSet cached_columns(const std::vector<std::uint64_t>& directions,
                           ColumnCounts* counts = nullptr);
  // Columns for directions anywhere in the field, given by their tangents [k] = (x, y) (point
  // sources off the grid): [k][cells], through the column cache, the missing ones simulated in
  // parallel.
  std::vector<float> columns_at(const std::vector<std::array<double, 2>>& tangents,
                                ColumnCounts* counts = nullptr);
  // How many of `directions` the column cache holds intact (computes nothing).
  std::size_t cached_count(const std::vector<std::uint64_t>& directions);

 private:
  std::string wisdom_key() const;  // what its FFT sizes follow from
  std::filesystem::path wisdom_path() const;

  CameraDescription camera_;
  std::filesystem::path run_dir_;
  CameraGeometry nominal_, assembled_;
  SimulationPlan plan_;
  MaskRaster raster_;  // rolled
  fft::Planning planning_;
  std::string wisdom_sha256_;
  std::unique_ptr<KirchhoffSimulator> simulator_;
};

// Canonical text of the simulation values that change F (all but the checkpoint interval).
std::string simulation_identity(const SimulationConfig& simulation);

}  // namespace lwir::optics
