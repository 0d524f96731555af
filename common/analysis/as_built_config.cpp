#include "common/analysis/as_built_config.h"

#include <fmt/format.h>

#include <system_error>

#include "common/core/errors.h"
#include "common/core/sha256.h"
#include "common/optics/simulation_config.h"

namespace lwir::analysis {
namespace fs = std::filesystem;
namespace {

constexpr const char* kCameraSections[] = {"ura", "geometry", "mask", "spectrum", "simulation"};

// The first difference between two JSON values, "geometry.mask_distance_um: 765 -> 800"; empty
// when equal.
std::string first_difference(const nlohmann::json& was, const nlohmann::json& now,
                             const std::string& path) {
  if (was == now) return "";
  if (was.is_object() && now.is_object()) {
    for (const auto& [key, value] : was.items()) {
      const std::string where = path.empty() ? key : path + "." + key;
      if (!now.contains(key)) return fmt::format("{}: {} -> absent", where, value.dump());
      if (auto found = first_difference(value, now.at(key), where); !found.empty()) return found;
    }
    for (const auto& [key, value] : now.items())
      if (!was.contains(key))
        return fmt::format("{}: absent -> {}", path.empty() ? key : path + "." + key, value.dump());
  }
  return fmt::format("{}: {} -> {}", path, was.dump(), now.dump());
}

nlohmann::json parse_recorded(const std::string& text, const std::string& file,
                              const std::string& key) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw ConfigError(
        fmt::format("{}: simulation.calibration.{}: not the JSON calibrate wrote", file, key));
  }
}

}  // namespace

nlohmann::json camera_sections(const nlohmann::json& document) {
  nlohmann::json camera = nlohmann::json::object();
  for (const char* section : kCameraSections)
    if (document.contains(section)) camera[section] = document.at(section);
  if (camera.contains("simulation") && camera["simulation"].is_object())
    camera["simulation"].erase("calibration");
  return camera;
}

std::string as_built_unit(const fs::path& captures_dir, const std::string& captures_sha256,
                          const std::string& configured) {
  std::string name = configured;
  if (name.empty()) {
    auto folder = captures_dir.lexically_normal();
    if (folder.filename().empty()) folder = folder.parent_path();
    name = folder.filename().string() + "-" + captures_sha256.substr(0, 8);
  }
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) c = '_';
  return name;
}

fs::path as_built_config_path(const fs::path& artifact_dir, const std::string& run_name,
                              const std::string& unit) {
  return artifact_dir / (run_name + "-as-built-" + unit + ".json");
}

nlohmann::json as_built_document(const AsBuiltSource& source, const fs::path& path) {
  const auto base = fs::absolute(source.base_config);
  const auto relative_base = fs::relative(base, fs::absolute(path).parent_path()).string();
  const auto camera = camera_sections(config::resolve_config_document(base.string()));
  nlohmann::json simulation = source.fitted_simulation;
  simulation["calibration"] = {
      {"unit", source.unit},
      {"base_config", relative_base},
      {"base_camera", camera.dump()},
      {"fitted", source.fitted_simulation.dump()},
      {"captures", fs::absolute(source.captures_dir).lexically_normal().string()},
      {"captures_sha256", source.captures_sha256},
      {"calibration_artifact", fs::absolute(source.calibration_artifact).string()},
      {"calibration_sha256", source.calibration_sha256}};
  return {{"extends", relative_base},
          {"description",
           fmt::format("The camera of {} as built (unit {}), fitted by calibrate to the captures "
                       "in {} (as_built.json beside this file). simulation.calibration records "
                       "what it was fitted for; every load checks it.",
                       source.base_config.string(), source.unit, source.captures_dir.string())},
          {"simulation", simulation}};
}

void check_as_built_config(config::RunConfig& config) {
  if (!config.has_section("simulation")) return;
  // The record as the simulation section's parser reads it (keys and types checked there).
  auto node = config.section("simulation", "the as-built check");
  const auto simulation = optics::parse_simulation_config(node);
  if (!simulation.as_built) return;
  const auto& record = *simulation.as_built;
  const auto& document = config.document();
  const std::string& file = config.file_path();
  const auto recorded_base = parse_recorded(record.base_camera, file, "base_camera");
  const auto fitted = parse_recorded(record.fitted, file, "fitted");
  const auto base_path = fs::path(file).parent_path() / record.base_config;
  const std::string again = fmt::format(
      "calibrate again (make -f Makefile.pipeline CONFIG={} calibrate CAPTURES={}), or remove "
      "simulation.calibration to use it as an ordinary config",
      base_path.lexically_normal().string(), record.captures);

  // 1. The base still describes the camera the offsets were fitted for.
  nlohmann::json base;
  try {
    base = camera_sections(config::resolve_config_document(base_path.string()));
  } catch (const ConfigError& error) {
    throw ConfigError(
        fmt::format("{}: simulation.calibration.base_config: {}", file, error.what()));
  }
  if (const auto change = first_difference(recorded_base, base, ""); !change.empty())
    throw ConfigError(
        fmt::format("{}: simulation.calibration: the base config {} changed since this camera was "
                    "calibrated ({}); the fitted assembly holds for the old camera: {}",
                    file, base_path.lexically_normal().string(), change, again));
  // 2. This config's camera is the base plus the fit, nothing edited by hand.
  auto expected = recorded_base;
  expected["simulation"].merge_patch(fitted);
  if (const auto edit = first_difference(expected, camera_sections(document), ""); !edit.empty())
    throw ConfigError(fmt::format(
        "{}: simulation.calibration: the camera differs from what calibrate fitted ({}): {}", file,
        edit, again));
  // 3. The captures, where they still are, are the ones fitted.
  const fs::path manifest = fs::path(record.captures) / "captures.json";
  std::error_code error;
  if (fs::is_regular_file(manifest, error)) {
    const auto now = sha256_file_hex(manifest.string());
    if (now != record.captures_sha256)
      throw ConfigError(fmt::format(
          "{}: simulation.calibration.captures_sha256: {} changed since calibration ({} -> {}): {}",
          file, manifest.string(), record.captures_sha256.substr(0, 12), now.substr(0, 12), again));
  }
}

}  // namespace lwir::analysis
