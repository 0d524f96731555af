#pragma once
// Stage `kaist-sample`: a small KAIST-layout dataset of procedural thermal street scenes with
// annotated people, for machines without KAIST, so that kaist-synth runs everywhere
// (common/kaist/sample_generator.h). Writes artifacts/<run>/kaist-sample/ and a manifest.
#include <cstdint>
#include <string>

#include "common/cli/stage_main.h"
#include "common/io/artifact.h"

namespace lwir::stages {

void run_kaist_sample(cli::StageContext& context);

}  // namespace lwir::stages
