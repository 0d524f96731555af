#pragma once
// The one place a decoder kind becomes a reconstructor (recon/decoder_kind.h): each kind from
// the run artifacts that hold it, for reconstruct, mtf and mtf-compare alike.
#include <functional>
#include <string>
#include <vector>

#include "common/fft/fft.h"
#include "common/io/artifact.h"
#include "common/recon/decoder_kind.h"
#include "common/recon/reconstructor.h"
#include "common/ura/coded_aperture.h"

namespace lwir::stages {

struct DecoderSources {
  // A run's artifact by the stage that made it (bfgs-fit: U* and the plain decoder's gain, and
  // the flat response; tikhonov: F*).
  std::function<io::InputArtifact(const std::string& stage)> open;
  int width = 0, height = 0;
  // The whole F when the caller holds it: the direct decoder's flat response is taken from it.
  const std::vector<float>* f = nullptr;
  const ura::CodedAperture* aperture = nullptr;  // the plain URA decoder's pattern
};

recon::Reconstructor make_reconstructor(recon::DecoderKind kind, const DecoderSources& sources,
                                        int batch,
                                        fft::Planning planning = fft::Planning::estimate);

}  // namespace lwir::stages
