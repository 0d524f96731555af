#include "common/recon/ustar_artifact.h"

namespace lwir::recon {

UstarModel read_ustar_model(const io::InputArtifact& artifact) {
  const auto& file = artifact.file();
  UstarModel model;
  model.width = int(file.int_attribute("/", "cells_x"));
  model.height = int(file.int_attribute("/", "cells_y"));
  model.terms = int(file.int_attribute("/", "terms"));
  const std::uint64_t n = model.size(), terms = std::uint64_t(model.terms);
  model.alpha = artifact.read<double>("/alpha", {terms, n}).data;
  model.beta = artifact.read<double>("/beta", {terms, n}).data;
  model.u = artifact.read<double>("/u", {n}).data;
  model.v = artifact.read<double>("/v", {n}).data;
  model.decoder = artifact
                      .read<double>("/decoder", {terms, std::uint64_t(model.height),
                                                 std::uint64_t(model.width)})
                      .data;
  return model;
}

}  // namespace lwir::recon
