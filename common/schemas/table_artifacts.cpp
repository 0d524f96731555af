#include "common/schemas/table_artifacts.h"

namespace lwir::schemas {

void write_misalignment_artifact(const std::string& path, const nlohmann::json& table,
                                 const io::Provenance& provenance) {
  io::write_json_artifact(path, provenance, "table", table);
}

nlohmann::json read_misalignment_table(const io::InputArtifact& input) {
  return io::read_json_attribute(input, "table", {"target_cells"});
}

void write_design_study_artifact(const std::string& path, const nlohmann::json& table,
                                 const io::Provenance& provenance) {
  io::write_json_artifact(path, provenance, "table", table);
}

nlohmann::json read_design_study_table(const io::InputArtifact& input) {
  return io::read_json_attribute(input, "table", {"designs", "claims"});
}

void write_mtf_compare_artifact(const std::string& path, const nlohmann::json& table,
                                const io::Provenance& provenance) {
  io::write_json_artifact(path, provenance, "table", table);
}

nlohmann::json read_mtf_compare_table(const io::InputArtifact& input) {
  return io::read_json_attribute(input, "table", {"designs", "claims"});
}

}  // namespace lwir::schemas
