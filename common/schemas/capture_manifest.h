#pragma once
// captures.json (docs/calibration.md): what a folder of point-source captures holds, the input of
// stage `calibrate` and the output of `calibrate --make-captures`; the one reader and writer.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lwir::schemas {

// DIR/captures.json (docs/calibration.md): the flats and, per frame, its file and direction.
struct CaptureManifest {
  std::filesystem::path directory;
  std::string flat_cold, flat_hot;  // frame sources, relative to the directory
  struct Frame {
    std::string file;  // an image or an HDF5 stack (averaged), relative to the directory
    double tangent_x = 0, tangent_y = 0;
  };
  std::vector<Frame> frames;
  nlohmann::json truth;  // synthetic captures: the perturbation they were made with; else null
  // The blackbody temperatures of the cold and the hot flat (`flat_temperatures_k`), when the
  // lab gives them: they put the frames' noise and the fit's residual in kelvin. Else 0.
  double flat_cold_k = 0, flat_hot_k = 0;
};
inline constexpr const char* kCaptureManifest = "captures.json";
// ConfigError (exit 2) naming the file and the key when it is missing or malformed.
CaptureManifest read_capture_manifest(const std::filesystem::path& directory);
void write_capture_manifest(const std::filesystem::path& path, const CaptureManifest& manifest);

}  // namespace lwir::schemas
