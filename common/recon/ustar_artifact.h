#pragma once
// ustar.h5 (schema ustar/3, docs/artifacts.md), the artifact of stage `bfgs-fit`: the fitted
// decoder U* (paper eqs. 3-4), F 1 for the direct decoder's flat field, the fit's record and the
// quality report; the one writer and reader, below the stages that read it (reconstruct,
// kaist-synth, mtf, misalignment, the design study, the report, the decoder factory).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/io/artifact.h"
#include "common/recon/image_quality.h"
#include "common/recon/quality_report.h"
#include "common/recon/ustar.h"

namespace lwir::recon {

// What the fit's objective was, in words (the attribute `fit_objective`, the convergence plot).
std::string ustar_objective_description(const UstarConfig& config);

// `flat_response`: F 1, the sensor image of a flat unit scene (the direct decoder's flat field);
// `noise_figures`: CameraNoiseReport::to_json, the root attribute `noise_figures`.
void write_ustar_artifact(const std::string& path, const UstarModel& model,
                          const UstarFitReport& report, const QualityReport& quality,
                          const UstarConfig& config, const std::vector<float>& flat_response,
                          const nlohmann::json& noise_figures, const io::Provenance& provenance);
// The fitted model, for reconstruct, kaist-synth, mtf and the studies.
UstarModel read_ustar_model(const io::InputArtifact& input);

// /flat_response [cells_y][cells_x]: F 1 (a RuntimeError naming the file if it predates it).
std::vector<float> read_flat_response(const io::InputArtifact& input);

// The fit and its quality report, without the model (for the report). The scalars are the root
// attributes, written and read by one table.
struct UstarSummary {
  int cells_x = 0, cells_y = 0, terms = 0, iterations = 0, evaluations = 0;
  int decoder_fitted = 0;  // 1: the decoder G fitted too; 0: the URA's own
  double seconds = 0, initial_objective = 0, objective = 0, relative_error = 0;
  double flat_field_error = 0, flat_field_weight = 0;
  double decoder_flat_gain = 0;  // x = gain * U^-1 y: the plain decoder's one flat-field gain
  std::string fit_objective, stop_reason;
  std::vector<std::string> methods, scenes;  // U^-1, U*, F*; the scenes' names
  std::vector<ImageScores> scores;           // [method][scene]
  nlohmann::json noise_figures;              // CameraNoiseReport; null before session 15
};
UstarSummary read_ustar_summary(const io::InputArtifact& input);

}  // namespace lwir::recon
