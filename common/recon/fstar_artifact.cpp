#include "common/recon/fstar_artifact.h"

#include <fmt/format.h>

#include <array>

#include "common/core/errors.h"
#include "common/io/attribute_table.h"

namespace lwir::recon {
namespace {

using Row = io::AttributeRow<FstarArtifact>;
const std::array<Row, 11> kAttributes{{
    {"mu", &FstarArtifact::mu},
    {"mu_relative", &FstarArtifact::mu_relative},
    {"mu_choice", &FstarArtifact::mu_choice},
    {"mu_by_error", &FstarArtifact::mu_by_error},
    {"mu_by_gcv", &FstarArtifact::mu_by_gcv},
    {"condition_number", &FstarArtifact::condition_number},
    {"regularised_condition_number", &FstarArtifact::regularised_condition_number},
    {"full_scale_signal", &FstarArtifact::full_scale_signal},
    {"noise_sigma", &FstarArtifact::noise_sigma},
    {"cells_x", &FstarArtifact::cells_x},
    {"cells_y", &FstarArtifact::cells_y},
}};

}  // namespace

void write_fstar_artifact(const std::string& path, const FstarArtifact& artifact,
                          const io::Provenance& provenance) {
  const std::uint64_t n = artifact.size(), points = artifact.sweep.mu.size();
  io::ArtifactWriter writer(path, provenance);
  writer.write("/Fstar", artifact.fstar, {n, n}, io::DatasetOptions{{128, 128}, 0});
  writer.write("/singular_values", artifact.singular_values, {n});
  writer.write("/mu_sweep/mu", artifact.sweep.mu, {points});
  writer.write("/mu_sweep/error", artifact.sweep.error, {points});
  writer.write("/mu_sweep/gcv", artifact.sweep.gcv, {points});
  io::write_attributes(writer.file(), kAttributes, artifact);
  writer.commit();
}

FstarArtifact read_fstar_summary(const io::InputArtifact& input) {
  FstarArtifact artifact;
  io::read_attributes(input.file(), kAttributes, artifact);
  return artifact;
}

FstarArtifact read_fstar_artifact(const io::InputArtifact& input, int width, int height) {
  FstarArtifact artifact = read_fstar_summary(input);
  if ((width > 0 && artifact.cells_x != width) || (height > 0 && artifact.cells_y != height))
    throw RuntimeError(fmt::format("{}: F* is for a {}x{} grid, expected {}x{}",
                                   input.record().path, artifact.cells_x, artifact.cells_y, width,
                                   height));
  const std::uint64_t n = artifact.size();
  artifact.fstar = input.read<float>("/Fstar", {n, n}).data;
  artifact.singular_values = input.read<double>("/singular_values", {n}).data;
  artifact.sweep.mu = input.read<double>("/mu_sweep/mu", {0}).data;
  artifact.sweep.error = input.read<double>("/mu_sweep/error", {0}).data;
  artifact.sweep.gcv = input.read<double>("/mu_sweep/gcv", {0}).data;
  return artifact;
}

}  // namespace lwir::recon
