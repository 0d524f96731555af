#pragma once
// Stage `sensor-sim`: what the simulated camera records. Test scenes (and KAIST LWIR frames when
// present) are imaged through F with the configured noise into binned sensor images; optionally
// also as raw bolometer frames behind a fixed-pattern gain/offset, with the two flat-field stacks a
// two-point NUC needs. The demo pipeline reconstructs these (docs/reconstruction.md). And its
// artifact sensor.h5 (docs/artifacts.md): the one writer and reader.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/bolometer/raw_frames.h"
#include "common/cli/stage_main.h"
#include "common/io/artifact.h"
#include "common/recon/temperature_scores.h"

namespace lwir::stages {

void run_sensor_sim(cli::StageContext& context);

}  // namespace lwir::stages
