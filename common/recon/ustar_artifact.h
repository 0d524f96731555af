#pragma once
// ustar.h5 (schema ustar/2, docs/artifacts.md): reading the fitted U* back for reconstruct and
// kaist-synth.
#include "common/io/artifact.h"
#include "common/recon/ustar.h"

namespace lwir::recon {

UstarModel read_ustar_model(const io::InputArtifact& artifact);

}  // namespace lwir::recon
