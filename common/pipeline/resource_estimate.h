#pragma once
// Peak memory and disk of the stages that scale with the camera, estimated from the config alone
// so that a camera too large for this machine is refused before any work (docs/pipeline.md,
// "Resource estimates"): the mask raster (fzp-mask), the simulator's grids and F (kirchhoff-sim)
// and the SVD (tikhonov). Each estimate is the sum of the stage's large buffers; the small ones
// and the libraries' own are in a fixed allowance.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/config/run_config.h"

namespace lwir::pipeline {

struct StageResources {
  std::string stage;
  std::uint64_t memory_bytes = 0;  // estimated peak resident memory
  std::uint64_t disk_bytes = 0;    // what the stage writes at most at once (outputs, checkpoint)
  double seconds = 0;              // wall time on `threads` threads, where modelled (else 0)
  std::string basis;               // what the estimate counts, e.g. "11557 x 11557 F, 2 threads"
};

// `threads`: the worker threads the stage will use; `shard_count`: 1, or N for `--shard I/N`.
// nullopt for the stages whose needs do not scale with the camera or whose sections are absent.
std::optional<StageResources> estimate_stage_resources(const std::string& stage,
                                                       config::RunConfig& config, int threads,
                                                       int shard_count = 1);

// The stage and every stage downstream of it (transitively), upstream first.
std::vector<std::string> stage_and_downstream(const std::string& stage);

// What this machine offers: MemAvailable of /proc/meminfo (0 when unreadable).
std::uint64_t available_memory_bytes();

// Checks `stage` (and, unless `self_only`, everything downstream of it that has an estimate)
// against the available memory and the free disk of `artifact_dir`, logs the stage's own
// estimate, and throws a RuntimeError naming the config, the stage and the numbers when one does
// not fit, unless `force` (then it warns).
void check_resources(const std::string& stage, config::RunConfig& config,
                     const std::string& artifact_dir, int threads, int shard_count, bool self_only,
                     bool force);

}  // namespace lwir::pipeline
