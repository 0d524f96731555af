// Stage `ura`: see common/stages/ura.h.
#include "common/cli/stage_main.h"
#include "common/stages/ura.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "ura", lwir::stages::run_ura);
}
