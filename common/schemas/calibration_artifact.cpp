#include "common/schemas/calibration_artifact.h"

namespace lwir::schemas {

void write_calibration_artifact(const std::string& path, const CalibrationArtifact& artifact,
                                const io::Provenance& provenance) {
  io::ArtifactWriter writer(path, provenance);
  io::write_json_attribute(writer, "calibration", artifact.calibration);
  const std::uint64_t frames =
      artifact.captured.size() / (std::size_t(artifact.width) * artifact.height);
  const io::Shape shape{frames, std::uint64_t(artifact.height), std::uint64_t(artifact.width)};
  writer.write("/captured", artifact.captured, shape);
  writer.write("/fitted", artifact.fitted, shape);
  writer.write("/nominal", artifact.nominal, shape);
  writer.commit();
}

nlohmann::json read_calibration(const io::InputArtifact& input) {
  return io::read_json_attribute(input, "calibration",
                                 {"parameters", "frames", "converged", "as_built_config"});
}

}  // namespace lwir::schemas
