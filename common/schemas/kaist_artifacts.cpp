#include "common/schemas/kaist_artifacts.h"

#include <array>

#include "common/io/attribute_table.h"

namespace lwir::schemas {
namespace {

using Row = io::AttributeRow<KaistSampleArtifact>;
const std::array<Row, 4> kSampleAttributes{{
    {"root", &KaistSampleArtifact::root},
    {"frames", &KaistSampleArtifact::frames},
    {"persons", &KaistSampleArtifact::persons},
    {"ignore_regions", &KaistSampleArtifact::ignore_regions},
}};

}  // namespace

void write_kaist_sample_artifact(const std::string& path, const KaistSampleArtifact& artifact,
                                 const io::Provenance& provenance) {
  io::ArtifactWriter writer(path, provenance);
  io::write_attributes(writer.file(), kSampleAttributes, artifact);
  writer.commit();
}

KaistSampleArtifact read_kaist_sample_artifact(const io::InputArtifact& input) {
  KaistSampleArtifact artifact;
  io::read_attributes(input.file(), kSampleAttributes, artifact);
  return artifact;
}

void write_kaist_synth_artifact(const std::string& path, const nlohmann::json& manifest,
                                const std::string& dataset_dir, const io::Provenance& provenance) {
  io::ArtifactWriter writer(path, provenance);
  io::write_json_attribute(writer, "manifest", manifest);
  writer.file().set_attribute("/", "dataset_dir", dataset_dir);
  writer.commit();
}

nlohmann::json read_kaist_synth_manifest(const io::InputArtifact& input) {
  return io::read_json_attribute(input, "manifest", {"cells", "noise_sigma", "splits", "state"});
}

}  // namespace lwir::schemas
