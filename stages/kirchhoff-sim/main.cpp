// Stage `kirchhoff-sim`: see common/stages/kirchhoff_sim.h.
#include "common/cli/stage_main.h"
#include "common/stages/kirchhoff_sim.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "kirchhoff-sim", lwir::stages::run_kirchhoff_sim);
}
