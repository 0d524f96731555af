// Stage `tikhonov`: the regularised inverse F* of F.h5 (common/stages/tikhonov.h).
#include "common/cli/stage_main.h"
#include "common/stages/tikhonov.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "tikhonov", lwir::stages::run_tikhonov);
}
