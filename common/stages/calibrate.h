#pragma once
// Stage `calibrate` (not in the default DAG: `make -f Makefile.pipeline calibrate CAPTURES=DIR`;
// docs/calibration.md): the camera as it was assembled, fitted to captured frames of a point
// source (analysis/assembly_fit.h), written as calibrate.h5, as_built.json, the figure of captured
// against simulated frames, and <run>-as-built.json, a config that extends the run's with the
// fitted geometry (make CONFIG=<it> bfgs-fit builds the as-built F, F* and U*). With
// `--make-captures DIR` it writes instead the synthetic captures of the camera perturbed by
// calibrate.synthetic.truth, through the bolometer's raw-frame model (calibrate_captures.h).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/cli/stage_main.h"
#include "common/io/artifact.h"

namespace lwir::stages {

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

// calibrate.h5 (docs/artifacts.md): the JSON attribute `calibration` (as_built.json's content)
// and /captured, /fitted, /nominal [frames][height][width]: the NUC-corrected binned frames and
// a F + b at the fitted and at the nominal geometry.
struct CalibrationArtifact {
  nlohmann::json calibration;
  int width = 0, height = 0;
  std::vector<float> captured, fitted, nominal;
};
void write_calibration_artifact(const std::string& path, const CalibrationArtifact& artifact,
                                const io::Provenance& provenance);
nlohmann::json read_calibration(const io::InputArtifact& input);

void run_calibrate(cli::StageContext& context);

}  // namespace lwir::stages
