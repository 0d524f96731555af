#pragma once
// Stage `kaist-sample`: a small KAIST-layout dataset of procedural thermal street scenes with
// annotated people, for machines without KAIST, so that kaist-synth runs everywhere
// (common/kaist/sample_generator.h). Writes artifacts/<run>/kaist-sample/ and a manifest.
#include <cstdint>
#include <string>

#include "common/cli/stage_main.h"
#include "common/io/artifact.h"

namespace lwir::stages {

// kaist_sample.h5 (docs/artifacts.md): where the sample lies and what it holds; the one writer
// and reader.
struct KaistSampleArtifact {
  std::string root;
  std::int64_t frames = 0, persons = 0, ignore_regions = 0;
};
void write_kaist_sample_artifact(const std::string& path, const KaistSampleArtifact& artifact,
                                 const io::Provenance& provenance);
KaistSampleArtifact read_kaist_sample_artifact(const io::InputArtifact& input);

void run_kaist_sample(cli::StageContext& context);

}  // namespace lwir::stages
