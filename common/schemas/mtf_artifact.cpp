#include "common/schemas/mtf_artifact.h"

#include <fmt/format.h>

#include "common/core/errors.h"

namespace lwir::schemas {

void write_mtf_artifact(const std::string& path, const MtfArtifact& artifact,
                        const io::Provenance& provenance) {
  if (artifact.reconstructions.size() != artifact.points * artifact.cells_x * artifact.cells_y)
    throw RuntimeError(fmt::format("{}: {} reconstruction values for {} points of {}x{} cells",
                                   path, artifact.reconstructions.size(), artifact.points,
                                   artifact.cells_x, artifact.cells_y));
  if (!artifact.table.contains("design") || !artifact.table["design"].is_string())
    throw RuntimeError(fmt::format("{}: the table names no design", path));
  io::ArtifactWriter writer(path, provenance);
  writer.write("/reconstructions", artifact.reconstructions,
               {artifact.points, artifact.cells_y, artifact.cells_x});
  writer.file().set_attribute("/", "design", artifact.table["design"].get<std::string>());
  io::write_json_attribute(writer, "table", artifact.table);
  writer.commit();
}

nlohmann::json read_mtf_table(const io::InputArtifact& input) {
  return io::read_json_attribute(input, "table", {"design", "cells", "noise_sigma", "points"});
}

}  // namespace lwir::schemas
