// Stage `kaist-eval`: see common/stages/kaist_eval.h.
#include "common/cli/stage_main.h"
#include "common/stages/kaist_eval.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "kaist-eval", lwir::stages::run_kaist_eval);
}
