#pragma once
// The one main wrapper of every stage: options, config loading and validation, logging prefix,
// signal-safe cleanup of partial outputs, and exceptions mapped to exit codes
// (ConfigError / usage -> 2, anything else -> 1).
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/cli/stage_context.h"

namespace lwir::cli {

using StageRun = std::function<void(StageContext&)>;
// glibc: frame-sized allocations from the heap, freed memory kept for reuse (stage_main calls
// it; benchmarks that mimic a stage call it too).
void keep_freed_memory_for_reuse();

int stage_main(int argc, char** argv, const std::string& stage_name, const StageRun& run);

}  // namespace lwir::cli
