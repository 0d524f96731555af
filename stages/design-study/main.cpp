// Stage `design-study`: see common/stages/design_study.h.
#include "common/cli/stage_main.h"
#include "common/stages/design_study.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "design-study", lwir::stages::run_design_study);
}
