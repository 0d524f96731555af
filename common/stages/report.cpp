// Long on purpose (about 600 lines): one class whose methods are the report's sections in page
// order, each reading its artifacts through their schemas; split, a section would be two files.
#include "common/stages/report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/core/code_version.h"
#include "common/core/errors.h"
#include "common/io/staged_directory.h"
#include "common/logging/log.h"
#include "common/optics/imaging_matrix.h"
#include "common/optics/mask_artifact.h"
#include "common/recon/fstar_artifact.h"
#include "common/recon/ustar_artifact.h"
#include "common/report/html_report.h"
#include "common/schemas/calibration_artifact.h"
#include "common/schemas/kaist_artifacts.h"
#include "common/schemas/mtf_artifact.h"
#include "common/schemas/reconstruct_artifact.h"
#include "common/schemas/table_artifacts.h"
#include "common/stages/camera_mtf.h"
#include "common/ura/ura_artifact.h"

namespace lwir::stages {
namespace {

namespace fs = std::filesystem;

std::string number(double value, int digits = 3) {
  return fmt::format("{:.{}g}", value, digits);
}

class RunReport {
 public:
  // The report folder is written fresh and swapped in whole: no image of an earlier report stays.
  explicit RunReport(cli::StageContext& context)
      : context_(context), staged_(context.output_path("report")), html_(staged_.path()) {}

  // The artifact of `stage` if it exists and belongs to this config; a note otherwise.
  std::optional<io::InputArtifact> input(const std::string& stage, const std::string& how) {
    const auto& info = pipeline::stage_info(stage);
    if (!fs::exists(context_.output_path(info.artifact))) {
      html_.missing(fmt::format("{} ({})", info.artifact, stage), how);
      return std::nullopt;
    }
    std::optional<io::InputArtifact> artifact;
    try {
      artifact = context_.open_input(stage);
    } catch (const RuntimeError& error) {  // made from another config: stale
      html_.missing(fmt::format("{} is stale ({})", info.artifact, error.what()), how);
      return std::nullopt;
    }
    artifacts_.push_back({stage, artifact->run_seconds(), artifact->created_utc()});
    return artifact;
  }

  // How to make what is missing, for this run's config.
  std::string run_command(const std::string& target) const {
    return fmt::format("Run make -f Makefile.pipeline CONFIG={} {}.", context_.config().file_path(),
                       target);
  }

  // One section; a section that cannot be read (an attribute or JSON key missing from an older
  // artifact) becomes a note instead of failing the whole report.
  template <class Section>
  void section(const std::string& name, Section&& build) {
    try {
      build();
    } catch (const std::exception& error) {
      html_.missing(name + " could not be read", error.what());
    }
  }
  // A figure of the run; skipped when its artifact was missing or stale (input() noted that).
  template <class Artifact>
  void figure(const Artifact& made_by, const std::string& file, const std::string& caption,
              const std::string& how) {
    if (made_by) html_.figure(context_.output_path(file), caption, how);
  }

  void camera() {
    html_.heading("Camera and mask");
    const auto ura = input("ura", run_command("ura"));
    const auto mask = input("fzp-mask", run_command("fzp-mask"));
    if (ura && mask) {
      const auto u = ura::read_ura_summary(*ura);
      const auto m = optics::read_mask_summary(*mask);
      html_.table(
          {"quantity", "value"},
          {{"pattern", fmt::format("{} {} x {}", u.family, u.width, u.height)},
           {"open cells", fmt::format("{} ({:.2f} %)", u.open_cells, 100 * u.open_fraction)},
           {"mask kind", m.design_label()},
           {"mask distance", number(m.mask_distance_um, 4) + " um"},
           {"cell pitch", number(m.cell_pitch_um) + " um"},
           {"mask size",
            fmt::format("{:.2f} x {:.2f} mm", m.mask_width_um / 1000, m.mask_height_um / 1000)},
           {"field of view",
            fmt::format("{:.1f} x {:.1f} deg", m.horizontal_fov_deg, m.vertical_fov_deg)}});
    }
    figure(ura, "ura_mosaic.png", "URA mosaic (open cells white)", "made by the ura stage");
    figure(mask, "mask_preview.png", "Mask raster, whole", "made by the fzp-mask stage");
    figure(mask, "mask_zoom.png", "Mask raster, zoomed on a few plates",
           "made by the fzp-mask stage");
  }

  void psfs() {
    html_.heading("Point-spread functions (columns of F)");
    const auto f = input("kirchhoff-sim", run_command("kirchhoff-sim"));
    if (f) {
      const auto camera = optics::read_imaging_matrix_summary(*f);
      html_.paragraph(fmt::format(
          "F over {} x {} directions; angular band limit {} deg; simulated misalignment: "
          "offset ({}, {}) um, gap change {} um, roll {} deg.",
          camera.cells_x, camera.cells_y, number(camera.band_limit_deg),
          number(camera.mask_offset_x_um), number(camera.mask_offset_y_um),
          number(camera.gap_change_um), number(camera.mask_roll_deg)));
    }
    figure(f, "psf_0deg.png", "PSF on axis", "made by kirchhoff-sim");
    figure(f, "psf_45deg.png", "PSF at 45 deg", "made by kirchhoff-sim");
    figure(f, "psf_corner.png", "PSF at the corner of the field", "made by kirchhoff-sim");
  }

  void regularisation() {
    html_.heading("Tikhonov inverse F*");
    const auto fstar = input("tikhonov", run_command("tikhonov"));
    if (fstar) {
      const auto summary = recon::read_fstar_summary(*fstar);
      html_.table({"quantity", "value"},
                  {{"mu (chosen by " + summary.mu_choice + ")", number(summary.mu)},
                   {"mu by simulated error / by GCV",
                    number(summary.mu_by_error) + " / " + number(summary.mu_by_gcv)},
                   {"condition number of F", number(summary.condition_number)},
                   {"regularised condition number", number(summary.regularised_condition_number)}});
    }
    figure(fstar, "tikhonov_sweep.png", "Reconstruction error and GCV against mu",
           "made by tikhonov");
  }

  // The camera's noise in scene units and, under noise.model "netd", in kelvin beside the lens
  // camera on the same sensor (bfgs-fit's noise figures; docs/reconstruction.md).
  void radiometry(const nlohmann::json& figures) {
    html_.heading("Radiometry and noise");
    if (figures.is_null()) {
      html_.paragraph("ustar.h5 predates the noise figures (session 15): rerun bfgs-fit.");
      return;
    }
    const double kelvin = figures.value("kelvin_per_unit", 0.0);
    auto cell = [&](double value) {
      return kelvin > 0 ? fmt::format("{:.4g} ({:.0f} mK)", value, 1e3 * value * kelvin)
                        : fmt::format("{:.4g}", value);
    };
    std::vector<std::vector<std::string>> rows;
    rows.push_back({"raw frame (the uniform step that moves a cell by one sigma)",
                    cell(figures.at("raw_centre").get<double>()),
                    cell(figures.at("raw_edge").get<double>())});
    for (const char* name : {"U^-1", "U*", "F*"}) {
      if (!figures.at("decoders").contains(name)) continue;
      const auto& value = figures.at("decoders").at(name);
      rows.push_back(
          {std::string(name) + fmt::format(" ({} noise draws)", value.at("draws").get<int>()),
           cell(value.at("centre").get<double>()), cell(value.at("edge").get<double>())});
    }
    if (figures.contains("lens_netd_k"))
      rows.push_back({figures.value("lens", std::string("lens camera")),
                      fmt::format("{:.1f} mK", 1e3 * figures.at("lens_netd_k").get<double>()),
                      "-"});
    const auto& noise = figures.at("noise");
    const auto kind =
        value_named(noise.value("model", std::string("relative")), recon::kNoiseModelNames);
    std::string model = "unknown";
    if (kind == recon::NoiseModel::relative)
      model = fmt::format("relative, {:g} % of the camera's full scale",
                          100 * noise.value("relative_sigma", 0.0));
    else if (kind == recon::NoiseModel::absolute)
      model = "absolute, the same sigma for every camera";
    else if (kind == recon::NoiseModel::netd) {
      const auto& sensor = noise.at("sensor");
      model = fmt::format(
          "the sensor's own, NETD {:g} mK at f/{:g}, {:g} K, {:g} Hz, {} frame(s) averaged "
          "({}); scene 0 = {:g} K, 1 = {:g} K; {:.4g} W per cell",
          sensor.at("netd_mk").get<double>(), sensor.at("f_number").get<double>(),
          sensor.at("scene_temperature_k").get<double>(), sensor.at("frame_rate_hz").get<double>(),
          sensor.at("frames_averaged").get<int>(), sensor.at("source").get<std::string>(),
          noise.at("scene").at("zero_k").get<double>(), noise.at("scene").at("one_k").get<double>(),
          noise.at("camera").at("frame_sigma_w").get<double>());
    }
    html_.paragraph(fmt::format(
        "Noise model: {}. Sensor noise sigma {:.4g} in F's units. NETD: the standard deviation of "
        "a uniform scene's reconstruction over noise draws, in scene units (1 = the scene's "
        "range){}.",
        model, figures.at("sigma").get<double>(),
        kelvin > 0 ? fmt::format(" and in mK at the scene's 0 ({:.4g} K per unit)", kelvin)
                   : std::string(" (no kelvin scale: ustar.h5 predates session 16)")));
    html_.table({"", "centre of the field", "middle of the side borders"}, rows);
    if (figures.contains("temperature_maps")) {
      std::vector<std::vector<std::string>> maps;
      for (const char* name : {"U^-1", "U*", "F*"}) {
        if (!figures.at("temperature_maps").contains(name)) continue;
        const auto& value = figures.at("temperature_maps").at(name);
        maps.push_back({name, fmt::format("{:.3f}", value.at("rmse_k").get<double>()),
                        fmt::format("{:.2f}", value.at("psnr_range_db").get<double>()),
                        fmt::format("{:.2f}", value.at("range_k").get<double>())});
      }
      html_.paragraph(
          "The quality scenes as temperature maps (scene values to kelvin by the exact band "
          "integral), means over the scenes:");
      html_.table(
          {"decoder", "RMS error (K)", "PSNR against the map's range (dB)", "mean range (K)"},
          maps);
    }
  }

  void ustar() {
    html_.heading("U* fit and reconstruction quality");
    const auto fit = input("bfgs-fit", run_command("bfgs-fit"));
    if (fit) {
      const auto summary = recon::read_ustar_summary(*fit);
      html_.paragraph(fmt::format(
          "U* with {} term(s), {} decoder: {} L-BFGS iterations in {} s, ||U* - F*|| / ||F*|| = {} "
          "({}).",
          summary.terms, summary.decoder_fitted ? "fitted" : "URA", summary.iterations,
          number(summary.seconds), number(summary.relative_error), summary.stop_reason));
      const std::size_t count = summary.scenes.size();
      std::vector<std::vector<std::string>> rows;
      for (std::size_t m = 0; m < summary.methods.size(); ++m) {
        const auto first = summary.scores.begin() + std::ptrdiff_t(m * count);
        const auto mean = recon::mean_scores({first, first + std::ptrdiff_t(count)});
        rows.push_back({summary.methods[m], fmt::format("{:.2f}", mean.psnr_range_db),
                        fmt::format("{:.3f}", mean.ssim_range),
                        fmt::format("{:.2f}", mean.psnr_peak1_db),
                        fmt::format("{:.3f}", mean.ssim_peak1), recon::score_text(mean.cw_ssim)});
      }
      html_.paragraph(
          "PSNR and SSIM against each scene's own dynamic range L = max - min of the truth "
          "(scikit-image's data_range; SSIM of Wang et al. with c1 = (0.01 L)^2, c2 = (0.03 L)^2), "
          "and with peak 1 (L = 1) as the project reported before; CW-SSIM (Wang and Simoncelli) "
          "against the truth; docs/reconstruction.md.");
      html_.table({fmt::format("method ({} scenes)", count), "mean PSNR dB (scene range)",
                   "mean SSIM (scene range)", "mean PSNR dB (peak 1)", "mean SSIM (peak 1)",
                   "mean CW-SSIM"},
                  rows);
    }
    if (fit) radiometry(recon::read_ustar_summary(*fit).noise_figures);
    figure(fit, "bfgs_convergence.png", "L-BFGS convergence", "made by bfgs-fit");
    figure(fit, "quality_contact_sheet.png",
           "Contact sheet: truth, U^-1 (plain decoder), U*, F* per scene (rows)",
           "made by bfgs-fit");
    if (const auto run = input("reconstruct", run_command("reconstruct"))) {
      const auto summary = schemas::read_reconstruct_artifact(*run);
      std::string scored;
      if (!summary.scores.empty()) {
        const auto mean = recon::mean_scores(summary.scores);
        scored = fmt::format(
            " Against the simulated truth: PSNR {:.2f} dB and SSIM {:.3f} against each frame's "
            "own range ({:.2f} dB and {:.3f} with peak 1), CW-SSIM {}.",
            mean.psnr_range_db, mean.ssim_range, mean.psnr_peak1_db, mean.ssim_peak1,
            recon::score_text(mean.cw_ssim));
      }
      if (!summary.temperature_scores.empty()) {
        const auto mean = recon::mean_temperature_score(summary.temperature_scores);
        scored += fmt::format(
            " As temperature maps: RMS error {:.3f} K, PSNR {:.2f} dB against each map's range "
            "(mean {:.2f} K).",
            mean.rmse_k, mean.psnr_range_db, mean.range_k);
      }
      html_.paragraph(fmt::format("reconstruct: {} frames ({} input) by {} at {} frames/s.{}",
                                  summary.frames, summary.input_kind, summary.method,
                                  number(summary.frames_per_second), scored));
      std::vector<fs::path> previews;
      const auto directory = context_.output_path("reconstruct");
      if (fs::is_directory(directory))
        for (const auto& entry : fs::recursive_directory_iterator(directory))
          if (entry.path().extension() == ".png") previews.push_back(entry.path());
      std::sort(previews.begin(), previews.end());
      for (std::size_t k = 0; k < std::min<std::size_t>(4, previews.size()); ++k) {
        // Named by the path below reconstruct/, so that equal names in subfolders stay apart.
        std::string name = previews[k].parent_path().lexically_relative(directory).string();
        std::replace(name.begin(), name.end(), '/', '_');
        html_.figure(previews[k], "reconstructed " + previews[k].filename().string(), "",
                     "reconstruct_" + (name == "." ? std::string() : name + "_"));
      }
    }
  }

  // The MTF table of mtf.h5 or lens_mtf.h5, with each decoder's NETD and, for a lens camera
  // under the sensor's noise, the ideal lens of its f-number beside it.
  void mtf_table(const io::InputArtifact& run) {
    const auto table = schemas::read_mtf_table(run);
    const double kelvin = table.value("kelvin_per_unit", 0.0);
    std::vector<std::vector<std::string>> netd_rows;
    const auto netd = table.value("netd_k", nlohmann::json::object());
    for (const auto& [decoder, figure] : netd.items())
      netd_rows.push_back({recon::decoder_label(decoder),
                           fmt::format("{:.1f} mK", 1e3 * figure.at("centre_k").get<double>()),
                           figure.value("edge_k", 0.0) > 0
                               ? fmt::format("{:.1f} mK", 1e3 * figure.at("edge_k").get<double>())
                               : std::string("-")});
    if (table.contains("ideal_lens")) {
      const auto& ideal = table.at("ideal_lens");
      const double ideal_k = ideal.at("netd_k").get<double>();
      netd_rows.push_back(
          {fmt::format("an ideal f/{:g} lens of transmission 1 on these cells (the datasheet "
                       "scaled)",
                       ideal.at("f_number").get<double>()),
           fmt::format("{:.1f} mK", 1e3 * ideal_k), "-"});
      if (netd.contains("direct")) {
        const double ratio = netd.at("direct").at("centre_k").get<double>() / ideal_k;
        html_.paragraph(
            fmt::format("This lens camera's NETD is {:.3f} times the ideal lens's: an effective "
                        "transmission of {:.3f}, the lens's absorption against the thin-element "
                        "model's light beyond the flat pupil's at high numerical aperture (above 1 "
                        "when that wins; docs/reconstruction.md).",
                        ratio, 1 / ratio));
      }
    }
    if (!netd_rows.empty() && kelvin > 0)
      html_.table({"NETD (a uniform scene's reconstruction)", "centre of the field",
                   "middle of the side borders"},
                  netd_rows);
    std::vector<std::vector<std::string>> rows;
    for (const auto& point : table.at("points")) {
      const bool measured = point.at("status") == "measured";
      rows.push_back(
          {recon::decoder_label(point.value("decoder", std::string("ustar"))),
           point.value("edge_contrast_k", 0.0) > 0
               ? fmt::format("{:g} K", point.at("edge_contrast_k").get<double>())
               : std::string("scene levels"),
           point.at("direction").get<std::string>(), number(point.at("angle_deg").get<double>()),
           measured
               ? fmt::format("{:.3f} +- {:.3f}", point.at("mtf50_cycles_per_cell").get<double>(),
                             point.at("mtf50_std_cycles_per_cell").get<double>())
               : point.at("status").get<std::string>(),
           measured ? fmt::format("{:.3f}", point.at("mtf50_cycles_per_degree").get<double>())
                    : point.at("reason").get<std::string>()});
    }
    html_.table(
        {"decoder", "edge", "direction", "angle deg", "MTF50 cycles/cell", "MTF50 cycles/deg"},
        rows);
  }

  void mtf() {
    html_.heading("MTF against incidence angle");
    // A lens or pinhole camera measured from columns of F (lens-mtf), when there is one.
    if (fs::exists(context_.output_path(pipeline::stage_info("lens-mtf").artifact)))
      if (const auto lens = input("lens-mtf", run_command("lens-mtf"))) {
        html_.heading("The camera of one aperture, from columns of F (lens-mtf)", 3);
        section("lens-mtf", [&] { mtf_table(*lens); });
        figure(lens, "lens_mtf.png",
               "Slanted-edge MTF curves (ISO 12233) per angle, direct decoder", "made by lens-mtf");
      }
    const auto run = input("mtf", run_command("mtf"));
    if (run) section("mtf", [&] { mtf_table(*run); });
    figure(run, "mtf.png", "Slanted-edge MTF curves (ISO 12233) per angle",
           "made by the mtf stage");
    figure(run, "mtf_edges.png",
           "Reconstructed edge targets (first noise draw), measured patch outlined; rows: "
           "decoder and direction, columns: angles",
           "made by the mtf stage");
    // Design studies are runs of their own (configs/studies/<study>.json, artifacts/<study>/
    // beside this run's artifacts): every one found there is shown.
    fs::path run_directory = context_.artifact_dir();
    if (!run_directory.has_filename()) run_directory = run_directory.parent_path();  // "a/b/"
    const fs::path root = run_directory.has_parent_path() ? run_directory.parent_path() : ".";
    const auto studies = studies_beside(root, "mtf_study.json");
    for (const auto& study : studies) {
      const std::string name = study.filename().string();
      html_.heading(fmt::format("Mask designs compared (study {}, {})", name,
                                (study / "mtf_study.json").string()),
                    3);
      section("study " + name, [&] {
        std::ifstream in(study / "mtf_study.json");
        const auto document = nlohmann::json::parse(in);
        std::vector<std::vector<std::string>> rows;
        for (const auto& claim : document.at("claims"))
          rows.push_back({claim.at("claim").get<std::string>(),
                          claim.at("verdict").get<std::string>(),
                          claim.at("evidence").get<std::string>()});
        html_.table({"paper claim", "verdict", "evidence"}, rows);
        html_.figure(study / "mtf_study.png",
                     "MTF per camera and decoder (paper Fig. 7): a colour per incidence angle, "
                     "diagonal edges dashed",
                     "", name + "_");
        if (fs::exists(study / "mtf50_against_angle.png"))
          html_.figure(study / "mtf50_against_angle.png",
                       "MTF50 against incidence angle, every camera: U* solid, F* dashed", "",
                       name + "_");
      });
    }
    if (studies.empty()) html_.missing("a mask-design MTF study", run_command("study-mtf"));
    design_studies(root);
  }

  // The folders under `root` holding `marker` (the studies run beside this run), sorted.
  static std::vector<fs::path> studies_beside(const fs::path& root, const std::string& marker) {
    std::vector<fs::path> studies;
    if (fs::is_directory(root))
      for (const auto& entry : fs::directory_iterator(root))
        if (fs::exists(entry.path() / marker)) studies.push_back(entry.path());
    std::sort(studies.begin(), studies.end());
    return studies;
  }

  // Design studies from columns of F on demand (artifacts/<study>/design_study.json beside the
  // run): the claims on their optics-limited MTF50s and the optics per angle.
  void design_studies(const fs::path& root) {
    const auto studies = studies_beside(root, "design_study.json");
    for (const auto& study : studies) {
      const std::string name = study.filename().string();
      html_.heading(fmt::format("Mask designs from columns of F (study {}, {})", name,
                                (study / "design_study.json").string()),
                    3);
      section("design study " + name, [&] {
        std::ifstream in(study / "design_study.json");
        const auto document = nlohmann::json::parse(in);
        std::vector<std::vector<std::string>> designs;
        for (const auto& design : document.at("designs"))
          designs.push_back({design.at("design").get<std::string>(),
                             design.at("run").get<std::string>(),
                             fmt::format("{} x {}", design.at("cells")[0].get<int>(),
                                         design.at("cells")[1].get<int>()),
                             fmt::format("{}", design.at("columns_simulated").get<int>() +
                                                   design.at("columns_reused").get<int>()),
                             fmt::format("{:.0f}", design.at("seconds").get<double>())});
        html_.table({"design", "run", "cells", "columns used", "seconds"}, designs);
        std::vector<std::vector<std::string>> rows;
        for (const auto& claim : document.at("claims"))
          rows.push_back({claim.at("claim").get<std::string>(),
                          claim.at("verdict").get<std::string>(),
                          claim.at("evidence").get<std::string>()});
        html_.table({"paper claim (optics-limited MTF50)", "verdict", "evidence"}, rows);
        html_.figure(study / "design_mtf.png",
                     "Optics-limited MTF (oracle-support Tikhonov on the patch's columns) per "
                     "design and angle, and MTF50 against angle",
                     "", name + "_");
        for (const char* metric : {"design_spot_power.png", "design_background.png",
                                   "design_modulation.png", "design_spot_fraction.png"})
          html_.figure(study / metric, "Optics per incidence angle, every design", "", name + "_");
      });
    }
    if (studies.empty())
      html_.missing("a mask-design study from columns of F", run_command("study-design"));
  }

  void misalignment() {
    html_.heading("Misalignment tolerance");
    const std::string how = run_command("study-misalignment");
    if (const auto run = input("misalignment", how)) {
      const auto table = schemas::read_misalignment_table(*run);
      std::vector<std::vector<std::string>> rows;
      for (const auto& [parameter, curve] : table.items())
        rows.push_back({parameter, curve.at("tolerance").get<double>() > 0
                                       ? number(curve.at("tolerance").get<double>())
                                       : std::string("not reached")});
      html_.table({"parameter", "tolerance (CW-SSIM 0.9)"}, rows);
      figure(run, "misalignment.png", "CW-SSIM against mask shift, gap change and roll", how);
    }
  }

  void calibration() {
    html_.heading("Calibration: the camera as built");
    const std::string how = run_command("calibrate CAPTURES=DIR");
    if (!context_.config().has_section("calibrate")) {
      html_.missing("calibrate.h5 (calibrate): this config has no calibrate section", how);
      return;
    }
    if (const auto run = input("calibrate", how)) {
      const auto document = schemas::read_calibration(*run);
      std::vector<std::vector<std::string>> rows;
      for (const auto& [parameter, p] : document.at("parameters").items())
        rows.push_back({parameter, number(p.at("nominal").get<double>()),
                        number(p.at("fitted").get<double>()), number(p.at("sigma").get<double>()),
                        p.contains("truth") ? number(p.at("truth").get<double>()) : "-"});
      html_.table({"parameter", "nominal", "fitted", "1 sigma", "truth (synthetic captures)"},
                  rows);
      std::vector<std::vector<std::string>> frames;
      for (const auto& frame : document.at("frames"))
        frames.push_back({frame.at("file").get<std::string>(),
                          fmt::format("{:.1f}, {:.1f}", frame.at("direction_deg")[0].get<double>(),
                                      frame.at("direction_deg")[1].get<double>()),
                          number(frame.at("rms_residual").get<double>()),
                          number(frame.at("rms_residual_nominal").get<double>()),
                          number(frame.at("noise_sigma").get<double>())});
      html_.table({"capture", "direction (deg)", "rms residual, fitted", "rms residual, nominal",
                   "noise sigma"},
                  frames);
      figure(run, "calibrate_frames.png",
             "Captured point sources against the simulated camera at the fitted and the nominal "
             "geometry",
             how);
    }
  }

  void kaist() {
    html_.heading("Synthetic lensless KAIST");
    if (const auto run = input("kaist-synth", run_command("kaist-synth"))) {
      const auto manifest = schemas::read_kaist_synth_manifest(*run);
      std::vector<std::vector<std::string>> rows;
      for (const auto& [split, counts] : manifest.at("splits").items())
        rows.push_back({split, std::to_string(counts.at("frames").get<int>()),
                        std::to_string(counts.at("crops").get<int>()),
                        std::to_string(counts.at("labels").get<int>())});
      html_.table({"split", "frames", "crops", "regular labels"}, rows);
      const fs::path images = context_.output_path("kaist-synth") / "images";
      std::vector<fs::path> lensless;
      if (fs::is_directory(images))
        for (const auto& entry : fs::recursive_directory_iterator(images))
          if (entry.path().parent_path().filename() == "lwir_lensless" &&
              entry.path().extension() == ".png")
            lensless.push_back(entry.path());
      std::sort(lensless.begin(), lensless.end());
      if (!lensless.empty()) {
        const auto& sample = lensless.front();
        const auto video = sample.parent_path().parent_path();
        for (const char* kind : {"visible", "lwir", "lwir_lensless"})
          html_.figure(video / kind / sample.filename(),
                       fmt::format("{} {}", kind, sample.filename().string()), "",
                       std::string("kaist_") + kind + "_");
      }
    }
    if (fs::exists(context_.output_path("kaist_eval.h5"))) {
      if (const auto eval = input("kaist-eval", run_command("kaist-eval")))
        figure(eval, "kaist_eval_reasonable-all.png", "Miss rate against FPPI, Reasonable (all)",
               "made by kaist-eval");
    }
  }

  // The picture `make dag` draws (pipelines/dag.sh); `make report` draws it just before this
  // stage runs, so it shows the pipeline's state when the report was made.
  void dag() {
    html_.heading("Pipeline DAG");
    html_.figure(
        context_.output_path("dag/dag.png"),
        "The run's stages (nodes: stage, artifact, state; colour: up to date, stale, "
        "running, never run) and the artifacts each reads (edges), when the report was made",
        run_command("dag"));
  }

  void run_times() {
    html_.heading("Run times");
    std::vector<std::vector<std::string>> rows;
    double total = 0;
    for (const auto& artifact : artifacts_) {
      const bool known = std::isfinite(artifact.seconds);
      rows.push_back({artifact.stage,
                      known ? fmt::format("{:.1f}", artifact.seconds) : "not recorded",
                      artifact.created});
      if (known) total += artifact.seconds;
    }
    rows.push_back({"total", fmt::format("{:.1f}", total), ""});
    html_.table({"stage", "seconds", "created (UTC)"}, rows);
  }

  // index.html appears only after its images were checked (HtmlReport::write).
  fs::path write() {
    const auto index =
        html_.write(fmt::format("lensless-lwir report: {}", context_.config().name()),
                    fmt::format("config {} - code {} - images {}", context_.config().file_path(),
                                code_version(), html_.image_files().size()));
    staged_.commit();
    return staged_.final_path() / index.filename();
  }
  const report::HtmlReport& html() const { return html_; }

 private:
  struct ArtifactTime {
    std::string stage;
    double seconds;
    std::string created;
  };
  cli::StageContext& context_;
  io::StagedDirectory staged_;
  report::HtmlReport html_;
  std::vector<ArtifactTime> artifacts_;
};

}  // namespace

void run_report(cli::StageContext& context) {
  RunReport report(context);
  report.section("camera and mask", [&] { report.camera(); });
  report.section("PSFs", [&] { report.psfs(); });
  report.section("Tikhonov inverse", [&] { report.regularisation(); });
  report.section("U* fit and quality", [&] { report.ustar(); });
  report.section("MTF", [&] { report.mtf(); });
  report.section("misalignment", [&] { report.misalignment(); });
  report.section("calibration", [&] { report.calibration(); });
  report.section("synthetic KAIST", [&] { report.kaist(); });
  report.section("pipeline DAG", [&] { report.dag(); });
  report.run_times();
  const auto index = report.write();
  io::ArtifactWriter writer(context.output_path(context.stage().artifact).string(),
                            context.provenance());
  writer.file().set_attribute("/", "index", index.string());
  nlohmann::json images = report.html().image_files();
  writer.file().set_attribute("/", "images", images.dump());
  writer.commit();
  logging::log_info("{}: {} images", index.string(), report.html().image_files().size());
}

}  // namespace lwir::stages
