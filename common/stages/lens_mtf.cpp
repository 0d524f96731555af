#include "common/stages/lens_mtf.h"

#include "common/stages/camera_mtf.h"
#include "common/stages/mtf_results.h"

namespace lwir::stages {

void run_lens_mtf(cli::StageContext& context) {
  auto config = context.parse("mtf", analysis::parse_mtf_config);
  const auto noise = context.parse("noise", recon::parse_noise_config);
  // Direct decoding only; mtf.decoders, when given, must say so (columns_mtf refuses others).
  if (!(context.config().has_section("mtf") && context.section("mtf").has("decoders")))
    config.decoders = {recon::DecoderKind::direct};
  const CameraMtfInputs inputs{[&](const std::string& stage) { return context.open_input(stage); },
                               &context.config(), context.artifact_dir()};
  write_mtf_results(context, "lens_mtf", columns_mtf(inputs, config, noise), config);
}

}  // namespace lwir::stages
