// Stage `bfgs-fit`: the fast decoder U* fitted to F* (common/stages/bfgs_fit.h).
#include "common/cli/stage_main.h"
#include "common/stages/bfgs_fit.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "bfgs-fit", lwir::stages::run_bfgs_fit);
}
