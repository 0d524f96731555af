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
  node.finish();
  return config;
}

namespace {

const DesignResult* find_design(const std::vector<DesignResult>& designs, const std::string& kind) {
  for (const auto& design : designs)
    if (design.design == kind) return &design;
  return nullptr;
}

const DesignMtf50* find_point(const DesignResult& design, const DesignMtf50& like) {
  for (const auto& point : design.points)
    if (point.direction == like.direction && point.angle_deg == like.angle_deg && point.measured)
      return &point;
  return nullptr;
}

ClaimCheck not_evaluated(std::string claim, std::string why) {
  return {std::move(claim), "not evaluated", std::move(why)};
}

// `better` beats `worse` at every point both measured that passes `include`, comparing `value`.
template <class Include, class Value>
ClaimCheck beats_everywhere(std::string claim, const DesignResult& better,
                            const DesignResult& worse, Include include, Value value,
                            const char* unit) {
  int wins = 0, compared = 0;
  std::vector<std::string> lines;
  for (const auto& point : better.points) {
    if (!point.measured || !include(point)) continue;
    const auto* other = find_point(worse, point);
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
          fmt::format("{} wins {} of {} angles (MTF50, {}): {}", better.design, wins, compared,
                      unit, fmt::join(lines, "; "))};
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
      if (!point.measured) continue;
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
      checks.push_back({uniform, ratio <= config.uniformity_max_over_min ? "holds" : "fails",
                        fmt::format("MTF50 {:.3f} to {:.3f} cycles/cell (max/min {:.2f}) over {} "
                                    "of {} points up to {:g} deg",
                                    low, high, ratio, measured, total, widest)});
    }
  }

  const std::string beats_mura = "the tuned mask beats the MURA camera at every angle";
  if (!tuned || !mura)
    checks.push_back(not_evaluated(beats_mura, "needs an fzp and a mura run"));
  else  // different cameras (gap, cell count): compare angular resolution
    checks.push_back(beats_everywhere(
        beats_mura, *tuned, *mura, [](const DesignMtf50&) { return true; },
        [](const DesignMtf50& point) { return point.cycles_per_degree; }, "cycles/deg"));

  const std::string tuning =
      fmt::format("tuning beats no tuning at large angles (>= {:g} deg)", config.large_angle_deg);
  if (!tuned || !untuned)
    checks.push_back(not_evaluated(tuning, "needs an fzp and an fzp-untuned run"));
  else
    checks.push_back(beats_everywhere(
        tuning, *tuned, *untuned,
        [&](const DesignMtf50& point) { return point.angle_deg >= config.large_angle_deg; },
        [](const DesignMtf50& point) { return point.cycles_per_cell; }, "cycles/cell"));
  return checks;
}

}  // namespace lwir::analysis
