#pragma once
// The artifacts that are one JSON table (docs/artifacts.md), each under the attribute `table` with
// the keys its reader requires: misalignment.h5 (stage `misalignment`: per parameter its values,
// CW-SSIM and tolerance, and the target patch's cells), design_study.h5 (`design-study`: designs
// and claims) and mtf_study.h5 (`mtf-compare`: designs and claims). The one writer and reader of
// each, below the stages that read them (the report).
#include <nlohmann/json.hpp>
#include <string>

#include "common/io/artifact.h"

namespace lwir::schemas {

void write_misalignment_artifact(const std::string& path, const nlohmann::json& table,
                                 const io::Provenance& provenance);
nlohmann::json read_misalignment_table(const io::InputArtifact& input);

void write_design_study_artifact(const std::string& path, const nlohmann::json& table,
                                 const io::Provenance& provenance);
nlohmann::json read_design_study_table(const io::InputArtifact& input);

void write_mtf_compare_artifact(const std::string& path, const nlohmann::json& table,
                                const io::Provenance& provenance);
nlohmann::json read_mtf_compare_table(const io::InputArtifact& input);

}  // namespace lwir::schemas
