#include "common/stages/mtf.h"

#include "common/recon/measurement.h"
#include "common/stages/camera_mtf.h"
#include "common/stages/mtf_results.h"

namespace lwir::stages {

void run_mtf(cli::StageContext& context) {
  const auto config = context.parse("mtf", analysis::parse_mtf_config);
  const auto noise = context.parse("noise", recon::parse_noise_config);
  const CameraMtfInputs inputs{[&](const std::string& stage) { return context.open_input(stage); },
                               &context.config(), context.artifact_dir()};
  const auto camera = whole_f_mtf(inputs, config, noise);
  write_mtf_results(context, "mtf", camera, config);
}

}  // namespace lwir::stages
