#pragma once
// The pipeline's stages: what each reads from the config and from upstream, what it writes.
// This table is the only source of a stage's config slice (and so of what reruns when a key
// changes); pipelines/*.mk mirror its input edges, which tests/pipeline checks.
#include <string>
#include <vector>

#include "common/config/run_config.h"

namespace lwir::pipeline {

struct StageInfo {
  std::string name;     // executable lwir-<name>, make target <name>
  std::string version;  // bump when the stage's output changes meaning
  std::string summary;
  std::vector<std::string> sections;  // config sections read
  std::vector<std::string> inputs;    // upstream stages whose artifact is read
  std::string artifact;               // primary output, in artifacts/<run>/
  std::string schema;                 // schema id of that artifact (docs/artifacts.md)
  // Stage-specific options taking a value (--name VALUE), with their help lines.
  std::vector<std::pair<std::string, std::string>> options = {};
};

const std::vector<StageInfo>& all_stages();
// The stages of the main pipeline (`make -f Makefile.pipeline`), upstream first.
const std::vector<std::string>& main_pipeline_stages();
// Their rules for Makefile.pipeline: one `$(eval $(call lwir_stage,NAME,INPUTS,ARTIFACT))` each,
// so that the DAG is declared once, here.
std::string main_pipeline_make_rules();
// Throws std::out_of_range naming the stage if unknown.
const StageInfo& stage_info(const std::string& name);

// Every config section any stage reads, with its validator.
const config::SectionRegistry& section_registry();
// Rules that span sections, checked with every config load.
const std::vector<config::CrossCheck>& cross_checks();
// Values that come from the environment instead of the file (`make KAIST_ROOT=...`): applied to
// the document before validation, so that they are part of the stage's config slice and the DAG
// reruns what they change. Only where the config has the section.
struct EnvironmentOverride {
  const char* variable;
  const char* section;
  const char* key;
};
const std::vector<EnvironmentOverride>& environment_overrides();
// Loads and validates a run config against both, with the environment overrides applied.
config::RunConfig load_config(const std::string& path);

}  // namespace lwir::pipeline
