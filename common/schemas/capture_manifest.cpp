#include "common/schemas/capture_manifest.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "common/core/errors.h"
#include "common/analysis/assembly_fit.h"
#include "common/io/atomic_file.h"
#include "common/io/input_files.h"

namespace lwir::schemas {

namespace fs = std::filesystem;

CaptureManifest read_capture_manifest(const fs::path& directory) {
  const fs::path path = directory / kCaptureManifest;
  if (!fs::is_directory(directory))
    throw ConfigError(fmt::format("--captures {}: not a folder", directory.string()));
  if (!fs::exists(path))
    throw ConfigError(
        fmt::format("{}: missing; a capture folder holds its manifest "
                    "(docs/calibration.md)",
                    path.string()));
  io::note_input_file(path);
  nlohmann::json document;
  try {
    std::ifstream in(path);
    document = nlohmann::json::parse(in);
  } catch (const std::exception& error) {
    throw ConfigError(fmt::format("{}: not JSON: {}", path.string(), error.what()));
  }
  const auto fail = [&](const std::string& key, const std::string& message) {
    throw ConfigError(fmt::format("{}: {}: {}", path.string(), key, message));
  };
  // Every path is relative to the folder and stays in it (docs/calibration.md): no absolute
  // path, no "..", no link out of it.
  std::error_code ignored;
  const auto folder = fs::weakly_canonical(fs::absolute(directory), ignored);
  const auto inside = [&](const std::string& key, const std::string& name) {
    const auto colon = name.find(":/");
    const fs::path file = name.substr(0, colon);
    if (file.empty() || file.is_absolute())
      fail(key, fmt::format("\"{}\": must be a path relative to the captures folder", name));
    for (const auto& part : file)
      if (part == "..") fail(key, fmt::format("\"{}\": leaves the captures folder (\"..\")", name));
    const auto resolved = fs::weakly_canonical(folder / file, ignored);
    const auto relative = resolved.lexically_relative(folder);
    if (relative.empty() || *relative.begin() == "..")
      fail(key, fmt::format("\"{}\": resolves to {}, outside the captures folder {} (a link?)",
                            name, resolved.string(), folder.string()));
  };
  CaptureManifest manifest;
  manifest.directory = directory;
  for (auto [key, target] :
       {std::pair{"flat_cold", &manifest.flat_cold}, {"flat_hot", &manifest.flat_hot}}) {
    if (!document.contains(key) || !document.at(key).is_string())
      fail(key,
           "missing: the flat-field frames of the two-point NUC (a file, folder, glob or "
           "file.h5:/dataset)");
    *target = document.at(key).get<std::string>();
    inside(key, *target);
  }
  if (document.contains("flat_temperatures_k")) {
    const auto& value = document.at("flat_temperatures_k");
    if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number())
      fail("flat_temperatures_k", "must be two numbers: the cold and the hot flat's kelvin");
    manifest.flat_cold_k = value[0].get<double>();
    manifest.flat_hot_k = value[1].get<double>();
    if (!(manifest.flat_cold_k >= 100 && manifest.flat_hot_k <= 1000 &&
          manifest.flat_hot_k > manifest.flat_cold_k))
      fail("flat_temperatures_k",
           fmt::format("[{}, {}]: must lie within 100-1000 K, the hot above the cold",
                       manifest.flat_cold_k, manifest.flat_hot_k));
  }
  if (!document.contains("frames") || !document.at("frames").is_array() ||
      document.at("frames").empty())
    fail("frames", "missing or empty: one entry per captured direction");
  const auto& frames = document.at("frames");
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const std::string at = fmt::format("frames[{}]", k);
    const auto& entry = frames[k];
    if (!entry.is_object() || !entry.contains("file") || !entry.at("file").is_string())
      fail(at + ".file", "missing: the frame's file (an image or file.h5[:/dataset])");
    CaptureManifest::Frame frame;
    frame.file = entry.at("file").get<std::string>();
    inside(at + ".file", frame.file);
    const bool tangent = entry.contains("tangent"), angle = entry.contains("direction_deg");
    if (tangent == angle)
      fail(at,
           "give the source's direction as \"tangent\": [tx, ty] or \"direction_deg\": "
           "[ax, ay] (one of them)");
    const auto& value = entry.at(tangent ? "tangent" : "direction_deg");
    const std::string key = at + (tangent ? ".tangent" : ".direction_deg");
    if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number())
      fail(key, "must be two numbers (x, y)");
    const double x = value[0].get<double>(), y = value[1].get<double>();
    if (!tangent && (std::abs(x) >= 89 || std::abs(y) >= 89))
      fail(key, "angles must lie within (-89, 89) degrees");
    frame.tangent_x = tangent ? x : std::tan(x * std::numbers::pi / 180);
    frame.tangent_y = tangent ? y : std::tan(y * std::numbers::pi / 180);
    manifest.frames.push_back(frame);
  }
  if (document.contains("synthetic_truth")) {
    // Read before the fit (it only reports the error against it), so refused before any work.
    const auto& truth = document.at("synthetic_truth");
    if (!truth.is_object()) fail("synthetic_truth", "must be an object of parameter: number");
    // The assembly parameters are compared with the fit; the rest (levels, seeds) is a record.
    for (int k = 0; k < analysis::Assembly::size; ++k) {
      const std::string name = analysis::assembly_parameter_name(k);
      if (!truth.contains(name)) continue;
      const auto& value = truth.at(name);
      if (!value.is_number() || !std::isfinite(value.get<double>()))
        fail("synthetic_truth." + name, fmt::format("{} is not a finite number", value.dump()));
    }
    manifest.truth = truth;
  }
  return manifest;
}

void write_capture_manifest(const fs::path& path, const CaptureManifest& manifest) {
  nlohmann::json document = {{"flat_cold", manifest.flat_cold}, {"flat_hot", manifest.flat_hot}};
  document["frames"] = nlohmann::json::array();
  for (const auto& frame : manifest.frames)
    document["frames"].push_back(
        {{"file", frame.file}, {"tangent", {frame.tangent_x, frame.tangent_y}}});
  if (!manifest.truth.is_null()) document["synthetic_truth"] = manifest.truth;
  if (manifest.flat_hot_k > 0)
    document["flat_temperatures_k"] = {manifest.flat_cold_k, manifest.flat_hot_k};
  io::write_text_atomically(path, document.dump(2) + "\n");
}

}  // namespace lwir::schemas
