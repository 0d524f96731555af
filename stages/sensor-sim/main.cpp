// Stage `sensor-sim`: see common/stages/sensor_sim.h.
#include "common/cli/stage_main.h"
#include "common/stages/sensor_sim.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "sensor-sim", lwir::stages::run_sensor_sim);
}
