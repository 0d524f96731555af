// Stage `fzp-mask`: see common/stages/fzp_mask.h.
#include "common/cli/stage_main.h"
#include "common/stages/fzp_mask.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "fzp-mask", lwir::stages::run_fzp_mask);
}
