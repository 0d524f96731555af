// Stage `bfgs-fit`: U* = alpha U^-1 beta + u v^T fitted to F* (paper eqs. 3-4, section 4.3 step 4)
// with L-BFGS; writes ustar.h5 and a convergence plot.
#include "common/cli/log.h"
#include "common/cli/stage_main.h"
#include "common/core/errors.h"
#include "common/io/line_plot.h"
#include "common/recon/ustar.h"
#include "common/ura/ura_artifact.h"

namespace {

using namespace lwir;

void run_bfgs_fit(cli::StageContext& context) {
  auto node = context.section("ustar");
  const auto config = recon::parse_ustar_config(node);
  const auto aperture = ura::read_ura_artifact(context.open_input("ura"));
  const auto fstar_input = context.open_input("tikhonov");
  const std::uint64_t n = std::uint64_t(aperture.width) * aperture.height;
  if (fstar_input.file().int_attribute("/", "cells_x") != aperture.width ||
      fstar_input.file().int_attribute("/", "cells_y") != aperture.height)
    throw RuntimeError(fmt::format("{}: F* is for a different grid than ura.h5 ({}x{})",
                                   fstar_input.record().path, aperture.width, aperture.height));
  const auto fstar = fstar_input.read<float>("/Fstar", {n, n}).data;

  recon::UstarFitReport report;
  const auto model = recon::fit_ustar(fstar, aperture, config, report);
  cli::log_info(
      "L-BFGS: {} iterations, {} evaluations, {:.1f} s; objective {:.4g} -> {:.4g}; "
      "||U* - F*|| / ||F*|| = {:.4g}{}",
      report.iterations, report.evaluations, report.seconds, report.initial_objective,
      report.objective, report.relative_error,
      report.stop_reason.empty() ? "" : " (line search stopped: " + report.stop_reason + ")");

  std::vector<double> evaluation(report.objective_history.size());
  for (std::size_t k = 0; k < evaluation.size(); ++k) evaluation[k] = double(k + 1);
  io::write_log_log_plot(context.output_path("bfgs_convergence.png").string(),
                         {{evaluation, report.objective_history, {0.3f, 0.8f, 0.4f}}});

  io::ArtifactWriter writer(context.output_path(context.stage().artifact).string(),
                            context.provenance());
  writer.write("/alpha", model.alpha, {n});
  writer.write("/beta", model.beta, {n});
  writer.write("/u", model.u, {n});
  writer.write("/v", model.v, {n});
  writer.write("/decoder", model.decoder,
               {std::uint64_t(aperture.height), std::uint64_t(aperture.width)});
  writer.write("/fit/objective_history", report.objective_history,
               {report.objective_history.size()});
  auto& file = writer.file();
  file.set_attribute("/", "cells_x", std::int64_t(aperture.width));
  file.set_attribute("/", "cells_y", std::int64_t(aperture.height));
  file.set_attribute("/", "iterations", std::int64_t(report.iterations));
  file.set_attribute("/", "evaluations", std::int64_t(report.evaluations));
  file.set_attribute("/", "seconds", report.seconds);
  file.set_attribute("/", "initial_objective", report.initial_objective);
  file.set_attribute("/", "objective", report.objective);
  file.set_attribute("/", "relative_error", report.relative_error);
  file.set_attribute(
      "/", "stop_reason",
      report.stop_reason.empty() ? "converged or iteration cap" : report.stop_reason);
  writer.commit();
}

}  // namespace

int main(int argc, char** argv) {
  return lwir::cli::stage_main(argc, argv, "bfgs-fit", run_bfgs_fit);
}
