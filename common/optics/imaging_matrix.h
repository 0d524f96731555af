#pragma once
// Computing, checkpointing and storing the imaging matrix F (paper eq. 1): column j is the
// sensor response (cells [s][r], row-major) to a unit-radiance direction cell j of the grid
// (docs/conventions.md). Columns are independent: they are computed in parallel, each with
// single-threaded FFTs, so a column's bits do not depend on the thread count, and a resumed or
// sharded run gives the same F as one uninterrupted run.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/io/artifact.h"
#include "common/optics/camera_geometry.h"
#include "common/optics/kirchhoff_simulator.h"
#include "common/optics/radiometry.h"

namespace lwir::optics {

// Direction-grid index -> propagation tangents (tan_x, tan_y).
std::array<double, 2> direction_tangents(const CameraGeometry& geometry, std::size_t index);

// Columns of F for a subset of directions, kept direction-major: columns[k] for directions[k].
struct ColumnSet {
  std::size_t cells = 0;
  std::vector<std::uint64_t> directions;
  std::vector<float> columns;      // [directions.size()][cells]
  std::vector<std::uint8_t> done;  // per direction
  std::size_t done_count() const;
};

// One thing a checkpoint must match to be resumed, e.g. {"code version", "0.1.0+6366793"}.
struct CheckpointIdentityPart {
  std::string name, value;  // value: no spaces (the parts are stored joined by spaces)
};

struct CheckpointPolicy {
  std::string path;  // empty: no checkpoints
  double interval_s = 120;
  std::vector<CheckpointIdentityPart> identity;
  std::string identity_string() const;  // the values joined by spaces, as stored
  std::string stale_path() const;       // where a checkpoint of another identity is kept aside
};

// Loads a checkpoint into `set` when it exists and matches `identity`; returns columns restored.
// A checkpoint of another identity is not resumed: the warning names the parts that differ, and
// the file is moved to stale_path() so that the new run's checkpoints do not overwrite hours of
// columns that the code version (or config) that wrote them could still resume; a stale file
// already there with at least as many columns stays instead. The caller removes both files once
// the output is committed.
std::size_t restore_checkpoint(const CheckpointPolicy& policy, ColumnSet& set);
void write_checkpoint(const CheckpointPolicy& policy, const ColumnSet& set);

// Computes every column not yet done, writing checkpoints on the way; `on_column(k)` (if set) is
// called, one at a time, as column k is done (the column cache stores it there, so that a killed
// study keeps what it computed).
void compute_columns(const KirchhoffSimulator& simulator, const CameraGeometry& geometry,
                     bool solid_angle_falloff, const CheckpointPolicy& policy, ColumnSet& set,
                     const std::function<void(std::size_t)>& on_column = {});

// Copies the columns of an opened F-shard/1 artifact into `set` (all directions, 0 .. n-1) and
// marks them done.
void add_shard_columns(const io::InputArtifact& shard, ColumnSet& set);

// F.h5 (schema F/1) or a shard of it (schema F-shard/1; its /F holds only its columns).
struct ImagingMatrixMetadata {
  const CameraGeometry* geometry = nullptr;
  const SimulationPlan* plan = nullptr;
  bool solid_angle_falloff = true;
  int shard_index = 0, shard_count = 1;
  double gap_change_um = 0;  // the assembled gap is mask_distance_um + this
  double mask_roll_deg = 0;
  std::string fft_wisdom_sha256;  // the measured FFT plans the columns were computed with
};
void write_imaging_matrix(const std::string& path, const ColumnSet& set,
                          const ImagingMatrixMetadata& metadata, io::Provenance provenance);

// F of an opened F/1 artifact with its direction grid: f [cells][directions], n = width x height;
// direction_tangents [directions][2] (tan x, tan y), row-major over the grid.
struct ImagingMatrix {
  int width = 0, height = 0;
  std::vector<float> f;
  std::vector<double> direction_tangents;
  std::size_t size() const { return std::size_t(width) * std::size_t(height); }
};
ImagingMatrix read_imaging_matrix(const io::InputArtifact& f_input);
// The columns of `directions` of a whole F [n][n] (row-major, as in ImagingMatrix::f),
// direction-major: [directions.size()][n], as a ColumnSet holds them.
std::vector<float> columns_of(const std::vector<float>& f, std::size_t n,
                              const std::vector<std::uint64_t>& directions);

// What F.h5 says about the simulated camera, without F (for the report).
struct ImagingMatrixSummary {
  int cells_x = 0, cells_y = 0;
  double band_limit_deg = 0;
  double mask_offset_x_um = 0, mask_offset_y_um = 0, gap_change_um = 0, mask_roll_deg = 0;
};
ImagingMatrixSummary read_imaging_matrix_summary(const io::InputArtifact& f_input);
// The radiometry of the camera F was simulated for, from its recorded config slice (geometry and
// spectrum); a RuntimeError naming the file when it records none (`why` says what needed it).
CameraRadiometry read_imaging_matrix_radiometry(const io::InputArtifact& f_input,
                                                const std::string& why);
// The spectrum section of its recorded config slice, as recorded (a RuntimeError as above).
nlohmann::json read_imaging_matrix_spectrum_slice(const io::InputArtifact& f_input,
                                                  const std::string& why);

}  // namespace lwir::optics
