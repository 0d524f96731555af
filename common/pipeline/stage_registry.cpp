#include "common/pipeline/stage_registry.h"

#include <stdexcept>

#include "common/ura/ura_config.h"

namespace lwir::pipeline {

const std::vector<StageInfo>& all_stages() {
  static const std::vector<StageInfo> stages = {
      {"ura",
       "1",
       "Singer URA / MURA pattern, its mosaic and exact decoder",
       {"ura"},
       {},
       "ura.h5",
       "ura/1"},
  };
  return stages;
}

const StageInfo& stage_info(const std::string& name) {
  for (const auto& stage : all_stages())
    if (stage.name == name) return stage;
  throw std::out_of_range("unknown stage '" + name + "'");
}

const config::SectionRegistry& section_registry() {
  static const config::SectionRegistry registry = {
      {"ura", [](config::ConfigNode& node) { ura::parse_ura_config(node); }},
  };
  return registry;
}

}  // namespace lwir::pipeline
