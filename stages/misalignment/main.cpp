// Stage `misalignment`: see common/stages/misalignment.h.
#include "common/cli/stage_main.h"
#include "common/stages/misalignment.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "misalignment", lwir::stages::run_misalignment);
}
