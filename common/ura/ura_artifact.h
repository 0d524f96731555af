#pragma once
// ura.h5: the coded-aperture pattern, its mosaic and decoder (schema in docs/artifacts.md).
#include <string>

#include "common/io/artifact.h"
#include "common/ura/coded_aperture.h"

namespace lwir::ura {

void write_ura_artifact(const std::string& path, const CodedAperture& aperture,
                        io::Provenance provenance);
// Rebuilds the aperture from an opened, checked ura.h5.
CodedAperture read_ura_artifact(const io::InputArtifact& artifact);

// What ura.h5 says about the pattern, without its arrays (for the report).
struct UraSummary {
  std::string family;
  int width = 0, height = 0, open_cells = 0;
  double open_fraction = 0;
};
UraSummary read_ura_summary(const io::InputArtifact& artifact);

}  // namespace lwir::ura
