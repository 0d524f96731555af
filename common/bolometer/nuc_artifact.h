#pragma once
// nuc.h5 (docs/artifacts.md): the two-point NUC that reconstruct computed from the flat fields of
// raw input, with where those flats came from; the one writer and reader.
#include <string>

#include "common/bolometer/nuc.h"
#include "common/io/artifact.h"

namespace lwir::bolometer {

struct NucArtifact {
  TwoPointNuc nuc;
  std::string cold_frames, hot_frames;  // the flat-field sources, as given
  int binning = 1;
};

void write_nuc_artifact(const std::string& path, const NucArtifact& artifact,
                        const io::Provenance& provenance);
NucArtifact read_nuc_artifact(const io::InputArtifact& input);

}  // namespace lwir::bolometer
