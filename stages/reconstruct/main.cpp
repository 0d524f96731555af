// Stage `reconstruct`: see common/stages/reconstruct.h.
#include "common/cli/stage_main.h"
#include "common/stages/reconstruct.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "reconstruct", lwir::stages::run_reconstruct);
}
