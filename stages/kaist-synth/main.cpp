// Stage `kaist-synth`: see common/stages/kaist_synth.h.
#include "common/cli/stage_main.h"
#include "common/stages/kaist_synth.h"

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "kaist-synth", lwir::stages::run_kaist_synth);
}
