#pragma once
// One design of `design-study`: a run's camera simulated per angle (columns of F on demand, from
// its column cache), the focal-spot optics of each column and the optics-limited MTF by
// oracle-support Tikhonov on patch columns (docs/studies.md); the stage module turns the outcomes
// of all designs into its tables, figures and claims.
#include <cstdint>
#include <string>
#include <vector>

#include "common/analysis/design_study.h"
#include "common/analysis/mtf_study.h"
#include "common/cli/shard.h"
#include "common/cli/stage_main.h"
#include "common/optics/camera_simulation.h"

namespace lwir::stages {

struct OpticsRow {
  analysis::GridPoint point;
  analysis::ColumnOptics optics;
};

struct MtfRow {
  analysis::GridPoint point;
  std::string status = "outside field of view", reason;
  int patch_width = 0, patch_rows = 0;
  double mu_relative = 0;
  analysis::MtfCurve curve;  // mean over the draws (oracle Tikhonov)
  double mtf50_std = 0;
  double fstar_mtf50 = 0, ustar_mtf50 = 0;  // compare_full_f only, cycles per cell
  double noise_std =
      0;  // the patch decoder's reconstructed noise at the edge's centre, scene units
};

struct DesignOutcome {
  std::string design, run;
  int width = 0, height = 0;
  std::vector<OpticsRow> optics;
  std::vector<MtfRow> mtf;
  double sigma = 0, full_scale = 0, full_scale_exact = 0, seconds = 0;
  // The raw frame's noise: sigma over the centre cell's response to a uniform scene (estimated
  // from the sampled columns), in scene units; times kelvin_per_unit (the scene's mapping at its
  // zero, noise.scene) it is the raw NETD.
  double raw_noise_centre = 0, kelvin_per_unit = 0;
  optics::ColumnCounts counts;
  std::string columns_from;  // "F.h5" (the run's whole F, up to date) or "column cache"
};

// `--shard I/N` and `--check-shards N`: the study's columns, numbered k over all runs in order,
// spread so that a process computes (into each run's column cache) those with k mod N = I, or
// counts per shard what the caches lack; no scores.
struct ColumnShards {
  cli::Shard shard;
  bool check_only = false;
  std::uint64_t next = 0;
  std::vector<std::size_t> missing;  // per shard, with check_only
  optics::ColumnCounts counts;
};

// The outcome of one run config's design. With `shards`, only fills (or, check_only, counts)
// that shard's columns in the run's column cache and scores nothing.
DesignOutcome study_design(cli::StageContext& context, const analysis::DesignStudyConfig& study,
                           const analysis::MtfStudyConfig& mtf, const std::string& run_config,
                           ColumnShards* shards = nullptr);

}  // namespace lwir::stages
