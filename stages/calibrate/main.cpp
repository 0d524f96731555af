// Stage `calibrate`: see common/stages/calibrate.h.
#include "common/cli/stage_main.h"
#include "common/stages/calibrate.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "calibrate", lwir::stages::run_calibrate);
}
