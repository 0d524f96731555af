// Stage `kaist-sample`: see common/stages/kaist_sample.h.
#include "common/cli/stage_main.h"
#include "common/stages/kaist_sample.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "kaist-sample", lwir::stages::run_kaist_sample);
}
