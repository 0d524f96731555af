#include "common/stages/kaist_sample.h"

#include "common/kaist/sample_generator.h"
#include "common/logging/log.h"
#include "common/recon/tikhonov.h"
#include "common/schemas/kaist_artifacts.h"

namespace lwir::stages {

void run_kaist_sample(cli::StageContext& context) {
  const auto config = context.parse("kaist_sample", kaist::parse_sample_config);
  const auto noise = context.parse("noise", recon::parse_noise_config);
  const auto root = context.output_path("kaist-sample");
  std::filesystem::remove_all(root);
  const auto summary = kaist::write_kaist_sample(root.string(), config, noise.seed + 77);
  logging::log_info("{} frame pairs with {} persons and {} ignore regions in {}", summary.frames,
                    summary.persons, summary.ignore_regions, root.string());
  schemas::write_kaist_sample_artifact(
      context.output_path(context.stage().artifact).string(),
      {root.string(), std::int64_t(summary.frames), std::int64_t(summary.persons),
       std::int64_t(summary.ignore_regions)},
      context.provenance());
}

}  // namespace lwir::stages
