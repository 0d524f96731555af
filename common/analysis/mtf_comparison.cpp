#include "common/analysis/mtf_comparison.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

namespace lwir::analysis {

MtfComparisonConfig parse_mtf_comparison_config(config::ConfigNode& node) {
  MtfComparisonConfig config;
  config.runs = node.get_string_array("runs", 1, 64);
  config.artifacts_root = node.get_string("artifacts_root", {}, "artifacts");
  config.uniformity_max_over_min = node.get_number("uniformity_max_over_min", 1, 100, 1.5);
  config.large_angle_deg = node.get_number("large_angle_deg", 0, 80, 30);
  config.max_relative_spread = node.get_number("max_relative_spread", 0, 10, 0.2);
  config.lens_angle_deg = node.get_number("lens_angle_deg", 0, 80, 12);
  if (node.has("mtf")) {
    auto mtf_node = node.child("mtf");
    config.measure = parse_mtf_config(mtf_node);
  }
  node.finish();
  return config;
}

namespace {

const DesignResult* find_design(const std::vector<DesignResult>& designs, const std::string& kind) {
  for (const auto& design : designs)
    if (design.design == kind) return &design;
  return nullptr;
}

// A lens camera: its label is the kind and its material ("fresnel-lens (HDPE profile)").
const DesignResult* find_lens(const std::vector<DesignResult>& designs) {
  for (const auto& design : designs)
    if (design.design.rfind("fresnel-lens", 0) == 0) return &design;
  return nullptr;
}

// Measured, and repeatable over the noise draws.
bool usable(const DesignMtf50& point, const MtfComparisonConfig& config) {
  return point.measured && point.cycles_per_cell > 0 &&
         point.spread_cycles_per_cell <= config.max_relative_spread * point.cycles_per_cell;
}

const DesignMtf50* find_point(const DesignResult& design, const DesignMtf50& like,
                              const MtfComparisonConfig& config) {
  for (const auto& point : design.points)
    if (point.direction == like.direction && point.angle_deg == like.angle_deg &&
        usable(point, config))
      return &point;
  return nullptr;
}

// "left out: fzp horizontal 0 deg (MTF50 0.42 +- 0.11)" for the measured points too noisy to use.
std::string left_out(const std::vector<const DesignResult*>& designs,
                     const MtfComparisonConfig& config) {
  std::vector<std::string> names;
  for (const auto* design : designs)
    for (const auto& point : design->points)
      if (point.measured && !usable(point, config))
        names.push_back(fmt::format("{} {} {:g} deg (MTF50 {:.3f} +- {:.3f})", design->design,
                                    point.direction, point.angle_deg, point.cycles_per_cell,
                                    point.spread_cycles_per_cell));
  return names.empty() ? std::string()
                       : fmt::format("; left out as noisy: {}", fmt::join(names, ", "));
}

ClaimCheck not_evaluated(std::string claim, std::string why) {
  return {std::move(claim), "not evaluated", std::move(why)};
}

// `better` beats `worse` at every point both measured that passes `include`, comparing `value`.
template <class Include, class Value>
ClaimCheck beats_everywhere(std::string claim, const DesignResult& better,
                            const DesignResult& worse, const MtfComparisonConfig& config,
                            Include include, Value value, const char* unit) {
  int wins = 0, compared = 0;
  std::vector<std::string> lines;
  for (const auto& point : better.points) {
    if (!usable(point, config) || !include(point)) continue;
    const auto* other = find_point(worse, point, config);
    if (!other) continue;
    ++compared;
    const bool win = value(point) > value(*other);
    wins += win;
    lines.push_back(fmt::format("{} {:g} deg: {:.3f} vs {:.3f}{}", point.direction, point.angle_deg,
                                value(point), value(*other), win ? "" : " (loses)"));
  }
  if (compared == 0)
    return not_evaluated(std::move(claim), fmt::format("no angle measured by both {} and {}",
                                                       better.design, worse.design));
  return {std::move(claim), wins == compared ? "holds" : "fails",
          fmt::format("{} wins {} of {} angles (MTF50, {}): {}{}", better.design, wins, compared,
                      unit, fmt::join(lines, "; "), left_out({&better, &worse}, config))};
}

}  // namespace

std::vector<ClaimCheck> check_paper_claims(const std::vector<DesignResult>& designs,
                                           const MtfComparisonConfig& config) {
  std::vector<ClaimCheck> checks;
  const auto* tuned = find_design(designs, "fzp");
  const auto* untuned = find_design(designs, "fzp-untuned");
  const auto* mura = find_design(designs, "mura");

  const std::string uniform =
      fmt::format("the tuned mask is roughly uniform over the field (MTF50 max/min <= {:g})",
                  config.uniformity_max_over_min);
  if (!tuned) {
    checks.push_back(not_evaluated(uniform, "no fzp run"));
  } else {
    double low = 1e300, high = 0, widest = 0;
    int measured = 0, total = 0;
    for (const auto& point : tuned->points) {
      ++total;
      if (!usable(point, config)) continue;
      ++measured;
      low = std::min(low, point.cycles_per_cell);
      high = std::max(high, point.cycles_per_cell);
      widest = std::max(widest, point.angle_deg);
    }
    if (measured < 2 || low <= 0) {
      checks.push_back(
          not_evaluated(uniform, fmt::format("{} of {} angles measured", measured, total)));
    } else {
      const double ratio = high / low;
      checks.push_back(
          {uniform, ratio <= config.uniformity_max_over_min ? "holds" : "fails",
           fmt::format("MTF50 {:.3f} to {:.3f} cycles/cell (max/min {:.2f}) over {} "
                       "of {} points up to {:g} deg{}",
                       low, high, ratio, measured, total, widest, left_out({tuned}, config))});
    }
  }

  const std::string beats_mura = "the tuned mask beats the MURA camera at every angle";
  if (!tuned || !mura)
    checks.push_back(not_evaluated(beats_mura, "needs an fzp and a mura run"));
  else  // different cameras (gap, cell count): compare angular resolution
    checks.push_back(beats_everywhere(
        beats_mura, *tuned, *mura, config, [](const DesignMtf50&) { return true; },
        [](const DesignMtf50& point) { return point.cycles_per_degree; }, "cycles/deg"));

  const auto* lens = find_lens(designs);
  const std::string beats_lens = fmt::format(
      "the tuned mask beats the Fresnel-lens camera beyond {:g} deg", config.lens_angle_deg);
  if (!tuned || !lens) {
    checks.push_back(not_evaluated(beats_lens, "needs an fzp and a fresnel-lens run"));
  } else {
    // Different cameras: angular resolution. Angles only the lensless camera sees are named.
    auto check = beats_everywhere(
        beats_lens, *tuned, *lens, config,
        [&](const DesignMtf50& point) { return point.angle_deg > config.lens_angle_deg; },
        [](const DesignMtf50& point) { return point.cycles_per_degree; }, "cycles/deg");
    std::vector<std::string> unseen;
    for (const auto& point : tuned->points) {
      if (!usable(point, config) || point.angle_deg <= config.lens_angle_deg) continue;
      for (const auto& other : lens->points)
        if (other.direction == point.direction && other.angle_deg == point.angle_deg &&
            other.outside_field)
          unseen.push_back(fmt::format("{} {:g} deg", point.direction, point.angle_deg));
    }
    if (!unseen.empty())
      check.evidence += fmt::format(
          "; outside the lens camera's field, seen only by the tuned "
          "mask: {}",
          fmt::join(unseen, ", "));
    checks.push_back(check);
  }

  const std::string tuning =
      fmt::format("tuning beats no tuning at large angles (>= {:g} deg)", config.large_angle_deg);
  if (!tuned || !untuned)
    checks.push_back(not_evaluated(tuning, "needs an fzp and an fzp-untuned run"));
  else
    checks.push_back(beats_everywhere(
        tuning, *tuned, *untuned, config,
        [&](const DesignMtf50& point) { return point.angle_deg >= config.large_angle_deg; },
        [](const DesignMtf50& point) { return point.cycles_per_cell; }, "cycles/cell"));
  return checks;
}

std::vector<ClaimCheck> check_paper_claims_per_decoder(const std::vector<DesignResult>& designs,
                                                       const MtfComparisonConfig& config) {
  std::vector<recon::DecoderKind> decoders;
  for (const auto& design : designs)
    if (design.decoder != recon::DecoderKind::direct &&
        std::find(decoders.begin(), decoders.end(), design.decoder) == decoders.end())
      decoders.push_back(design.decoder);
  if (decoders.size() <= 1) return check_paper_claims(designs, config);
  std::vector<ClaimCheck> checks;
  for (const auto& decoder : decoders) {
    std::vector<DesignResult> group;
    for (const auto& design : designs)
      if (design.decoder == decoder || design.decoder == recon::DecoderKind::direct)
        group.push_back(design);
    for (auto check : check_paper_claims(group, config)) {
      check.claim = fmt::format("{}: {}", recon::decoder_label(decoder), check.claim);
      checks.push_back(std::move(check));
    }
  }
  return checks;
}

nlohmann::json claims_to_json(const std::vector<ClaimCheck>& claims) {
  nlohmann::json array = nlohmann::json::array();
  for (const auto& claim : claims)
    array.push_back(
        {{"claim", claim.claim}, {"verdict", claim.verdict}, {"evidence", claim.evidence}});
  return array;
}

}  // namespace lwir::analysis
