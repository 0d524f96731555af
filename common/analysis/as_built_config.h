#pragma once
// The as-built config (docs/calibration.md, "The as-built config"): the run's config extended by
// the assembly calibrate fitted, with a record of what it was fitted for (simulation.calibration:
// optics/as_built_record.h). Every load checks that the record still holds: the base config's
// camera sections (ura, geometry, mask, spectrum, simulation) are those of the fit, the as-built
// config's own camera is the base plus the fit (not edited by hand), and the captures, where
// they still are, are the ones fitted. A config that fails is refused naming the key (exit 2).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "common/analysis/assembly_fit.h"
#include "common/config/run_config.h"

namespace lwir::analysis {

// The camera sections of a resolved config document, without the calibration record: what a
// calibration is valid for.
nlohmann::json camera_sections(const nlohmann::json& document);

// The unit's name: `configured` when given, else the captures folder's name and the first 8 hex
// digits of its captures.json's sha256, in [A-Za-z0-9._-].
std::string as_built_unit(const std::filesystem::path& captures_dir,
                          const std::string& captures_sha256, const std::string& configured);

struct AsBuiltSource {
  std::filesystem::path base_config;  // the run's config
  std::string unit;
  std::filesystem::path captures_dir;
  std::string captures_sha256;
  std::filesystem::path calibration_artifact;  // calibrate.h5
  std::string calibration_sha256;
  nlohmann::json fitted_simulation;  // the simulation keys of the fit
};
// <artifact_dir>/<run>-as-built-<unit>.json: one run directory per calibrated unit.
std::filesystem::path as_built_config_path(const std::filesystem::path& artifact_dir,
                                           const std::string& run_name, const std::string& unit);
// The as-built config's document, to be written at `path`.
nlohmann::json as_built_document(const AsBuiltSource& source, const std::filesystem::path& path);

// Throws ConfigError when `config` holds a calibration record that no longer holds.
void check_as_built_config(config::RunConfig& config);

}  // namespace lwir::analysis
