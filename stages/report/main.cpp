// Stage `report`: see common/stages/report.h.
#include "common/cli/stage_main.h"
#include "common/stages/report.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "report", lwir::stages::run_report);
}
