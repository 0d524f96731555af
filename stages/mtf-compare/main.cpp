// Stage `mtf-compare`: see common/stages/mtf_compare.h.
#include "common/cli/stage_main.h"
#include "common/stages/mtf_compare.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "mtf-compare", lwir::stages::run_mtf_compare);
}
