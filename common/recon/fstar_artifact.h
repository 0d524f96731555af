#pragma once
// Fstar.h5 (schema Fstar/1, docs/artifacts.md), the artifact of stage `tikhonov`: F* = V
// diag(s / (s^2 + mu)) U^T (paper eq. 2) with its singular values, its mu sweep and how mu was
// chosen; the one writer and reader, below the stages that read it (bfgs-fit, kaist-synth, mtf,
// the design study, the report, the decoder factory).
#include <cstdint>
#include <string>
#include <vector>

#include "common/io/artifact.h"
#include "common/recon/tikhonov.h"

namespace lwir::recon {

struct FstarArtifact {
  int cells_x = 0, cells_y = 0;
  std::vector<float> fstar;  // [directions][sensor cells]
  std::vector<double> singular_values;
  MuSweep sweep;
  std::string mu_choice;
  double mu = 0, mu_relative = 0, mu_by_error = 0, mu_by_gcv = 0;
  double condition_number = 0, regularised_condition_number = 0;
  double full_scale_signal = 0, noise_sigma = 0;
  std::uint64_t size() const { return std::uint64_t(cells_x) * std::uint64_t(cells_y); }
};

void write_fstar_artifact(const std::string& path, const FstarArtifact& artifact,
                          const io::Provenance& provenance);
// F* and its attributes; a RuntimeError naming the file when its grid is not width x height
// (0: any).
FstarArtifact read_fstar_artifact(const io::InputArtifact& input, int width = 0, int height = 0);
// The attributes alone: fstar, singular_values and sweep stay empty (for the report).
FstarArtifact read_fstar_summary(const io::InputArtifact& input);

}  // namespace lwir::recon
