// Stage `mtf`: see common/stages/mtf.h.
#include "common/cli/stage_main.h"
#include "common/stages/mtf.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "mtf", lwir::stages::run_mtf);
}
