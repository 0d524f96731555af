#pragma once
// Mask designs compared by their MTF against angle (paper Fig. 7) and the paper's claims checked
// on the numbers: the tuned FZP mask is roughly uniform over the field, it beats the MURA camera
// at every angle both measure, it beats the Fresnel-lens camera beyond 12 degrees, and tuning
// beats no tuning at large angles.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/analysis/mtf_study.h"
#include "common/config/config_node.h"
#include "common/recon/decoder_kind.h"

namespace lwir::analysis {

// The `mtf_compare` section.
struct MtfComparisonConfig {
  std::vector<std::string> runs;             // run configs, each with an `mtf` stage
  std::string artifacts_root = "artifacts";  // a run's artifacts: <root>/<run name>/
  double uniformity_max_over_min = 1.5;      // "roughly uniform": MTF50 max / min over the angles
  double large_angle_deg = 30;               // "large angles" for the tuning claim
  // Points whose MTF50 varies over the noise draws by more than this fraction (std / mean) are
  // shown but kept out of the claims: one noisy point should not decide a claim.
  double max_relative_spread = 0.2;
  double lens_angle_deg = 12;  // "beyond 12 degrees" of the Fresnel-lens claim
  // `mtf_compare.mtf` (the keys of the `mtf` section): when given, the study measures every run
  // itself with it, instead of reading each run's mtf.h5.
  std::optional<MtfStudyConfig> measure;
};
MtfComparisonConfig parse_mtf_comparison_config(config::ConfigNode& node);

// One measured or unmeasured point of a design (a row of an mtf.h5 table).
struct DesignMtf50 {
  std::string direction;
  double angle_deg = 0;
  bool measured = false;
  double cycles_per_cell = 0, cycles_per_degree = 0;
  double spread_cycles_per_cell = 0;  // std over the noise draws
  bool outside_field = false;         // the camera does not see this angle
};
struct DesignResult {
  std::string design;  // mask kind: fzp, fzp-untuned, pinhole, mura, fresnel-lens (...), ...
  std::string run;
  std::vector<DesignMtf50> points;
  recon::DecoderKind decoder = recon::DecoderKind::ustar;
};

struct ClaimCheck {
  std::string claim;
  std::string verdict;  // "holds", "fails" or "not evaluated"
  std::string evidence;
};

// The claims over the designs present (each needs its designs; otherwise "not evaluated").
std::vector<ClaimCheck> check_paper_claims(const std::vector<DesignResult>& designs,
                                           const MtfComparisonConfig& config);
// The claims once per practical decoder of the coded cameras (U*, F*; each claim's text starts
// with it), a lens camera's direct decoding taking part in each; once if there is only one.
std::vector<ClaimCheck> check_paper_claims_per_decoder(const std::vector<DesignResult>& designs,
                                                       const MtfComparisonConfig& config);
// [{claim, verdict, evidence}] as the studies write them (mtf_study.json, design_study.json).
nlohmann::json claims_to_json(const std::vector<ClaimCheck>& claims);

}  // namespace lwir::analysis
