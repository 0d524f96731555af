#pragma once
// Stage `kaist-synth` (paper section 5.2): a lensless version of the KAIST multispectral
// pedestrian dataset. Per frame and crop: visible and LWIR crops resized to r x s, the LWIR crop
// imaged through F with sensor noise and reconstructed with U* (optionally F*), annotations mapped
// into the crop; then COCO JSON per split, a manifest and optional HDF5 packs. Incremental and
// resumable: finished frames are skipped, a changed config or input rebuilds (docs/kaist-synth.md).
#include <nlohmann/json.hpp>
#include <string>

#include "common/cli/stage_main.h"
#include "common/io/artifact.h"

namespace lwir::stages {

// kaist_synth.h5: the manifest of the dataset written (docs/kaist-synth.md).
// kaist_synth.h5 (docs/artifacts.md): the dataset's manifest (the JSON attribute `manifest`, as
// manifest.json) and `dataset_dir`, where the dataset lies; the one writer and reader.
void write_kaist_synth_artifact(const std::string& path, const nlohmann::json& manifest,
                                const std::string& dataset_dir, const io::Provenance& provenance);
nlohmann::json read_kaist_synth_manifest(const io::InputArtifact& input);

void run_kaist_synth(cli::StageContext& context);

}  // namespace lwir::stages
