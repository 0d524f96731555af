#pragma once
// The KAIST artifacts (docs/artifacts.md): kaist_sample.h5 (stage `kaist-sample`: where the
// procedural sample lies and what it holds) and kaist_synth.h5 (`kaist-synth`: the dataset's
// manifest, as manifest.json, under the attribute `manifest`, and `dataset_dir`, where the dataset
// lies). The one writer and reader of each, below the stages that read them (the report).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "common/io/artifact.h"

namespace lwir::schemas {

struct KaistSampleArtifact {
  std::string root;
  std::int64_t frames = 0, persons = 0, ignore_regions = 0;
};
void write_kaist_sample_artifact(const std::string& path, const KaistSampleArtifact& artifact,
                                 const io::Provenance& provenance);
KaistSampleArtifact read_kaist_sample_artifact(const io::InputArtifact& input);

void write_kaist_synth_artifact(const std::string& path, const nlohmann::json& manifest,
                                const std::string& dataset_dir, const io::Provenance& provenance);
nlohmann::json read_kaist_synth_manifest(const io::InputArtifact& input);

}  // namespace lwir::schemas
