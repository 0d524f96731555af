#include "common/stages/camera_mtf.h"

#include <fmt/format.h>

#include "common/analysis/psf_mtf.h"
#include "common/core/errors.h"
#include "common/io/artifact.h"
#include "common/logging/log.h"
#include "common/optics/camera_simulation.h"
#include "common/optics/imaging_matrix.h"
#include "common/optics/mask_artifact.h"
#include "common/optics/radiometry.h"
#include "common/recon/decoder_noise.h"
#include "common/recon/fstar_artifact.h"
#include "common/recon/ustar_artifact.h"
#include "common/stages/decoder_factory.h"

namespace lwir::stages {
namespace {

void require_one_aperture(const io::InputArtifact& mask, const std::string& why) {
  const auto elements = optics::read_mask_foci(mask).count();
  if (elements != 1)
    throw ConfigError(
        fmt::format("{} images each direction on its own cell, which only a camera "
                    "of one aperture does (ura.family \"single\": a lens or "
                    "pinhole); {} has {} elements",
                    why, mask.record().path, elements));
}

recon::Reconstructor whole_f_decoder(const CameraMtfInputs& inputs, recon::DecoderKind kind,
                                     const optics::ImagingMatrix& imaging,
                                     const io::InputArtifact& mask) {
  if (kind == recon::DecoderKind::direct)
    require_one_aperture(mask, inputs.run->file_path() + ": mtf.decoders: \"direct\"");
  return make_reconstructor(kind, {inputs.open, imaging.width, imaging.height, &imaging.f}, 1);
}

std::string describe(const analysis::MtfEdge& edge) {
  return edge.contrast_k > 0
             ? fmt::format("{:g} K on {:g} K (scene {:.4f} to {:.4f})", edge.contrast_k,
                           edge.background_k, edge.cold_level, edge.hot_level)
             : edge.label();
}

}  // namespace

CameraMtf whole_f_mtf(const CameraMtfInputs& inputs, const analysis::MtfStudyConfig& config,
                      const recon::NoiseConfig& noise) {
  const auto mask = inputs.open("fzp-mask");
  const auto f_input = inputs.open("kirchhoff-sim");
  const auto imaging = optics::read_imaging_matrix(f_input);
  const auto camera_noise = recon::noise_for_imaging_matrix(noise, f_input);
  CameraMtf result;
  result.design = optics::read_mask_summary(mask).design_label();
  result.width = imaging.width;
  result.height = imaging.height;
  analysis::MtfCamera camera;
  const auto& tangents = imaging.direction_tangents;
  // Row-major direction grid: index 1 is one step in x, index r one step in y.
  camera.tangent_step_x = tangents[2] - tangents[0];
  camera.tangent_step_y = tangents[2 * std::size_t(imaging.width) + 1] - tangents[1];
  camera.measurement = recon::SimulatedCamera(
      imaging.f, imaging.width, imaging.height,
      recon::noise_sigma(camera_noise, imaging.f, imaging.size()), noise.seed + 31);
  result.noise_sigma = camera.measurement.noise_sigma();
  const auto spectrum =
      optics::read_imaging_matrix_radiometry(f_input, "for edges and NETD in kelvin").spectrum;
  const auto edges = analysis::mtf_edges(config, noise, spectrum);
  result.kelvin_per_unit = noise.scene.kelvin_per_unit(spectrum, 0.0);
  for (const auto& name : config.decoders) {
    const auto decoder = whole_f_decoder(inputs, name, imaging, mask);
    camera.decoder = &decoder;
    // Its NETD beside its MTF: what a thermal-camera designer asks first (64 draws: 9 % spread).
    constexpr int draws = 64;
    const auto spread = recon::decoder_noise(decoder, imaging.width, imaging.height,
                                             result.noise_sigma, draws, noise.seed + 600'000);
    result.netd.push_back({name, spread.centre * result.kelvin_per_unit,
                           spread.edge * result.kelvin_per_unit, draws});
    for (const auto& edge : edges) {
      logging::log_info(
          "{} camera {}x{}, decoder {}, edge {}, {} angles x {} directions, {} noise draws each",
          result.design, imaging.width, imaging.height, recon::decoder_label(name), describe(edge),
          config.angles_deg.size(), config.directions.size(), config.repeats);
      for (auto& point : analysis::mtf_against_angle(camera, analysis::with_edge(config, edge))) {
        point.decoder = name;
        point.edge = edge;
        result.points.push_back(std::move(point));
      }
    }
  }
  return result;
}

CameraMtf columns_mtf(const CameraMtfInputs& inputs, const analysis::MtfStudyConfig& config,
                      const recon::NoiseConfig& noise) {
  const auto mask = inputs.open("fzp-mask");
  require_one_aperture(
      mask, inputs.run->file_path() + ": lens-mtf (the direct decoder from columns of F)");
  for (const auto kind : config.decoders)
    if (kind != recon::DecoderKind::direct)
      throw ConfigError(fmt::format(
          "{}: mtf.decoders: a camera of one aperture measured from columns of F decodes "
          "directly, not with \"{}\"",
          inputs.run->file_path(), recon::decoder_name(kind)));
  CameraMtf result;
  result.design = optics::read_mask_summary(mask).design_label();
  const auto description = optics::describe_camera(*inputs.run, mask, "lens-mtf");
  optics::CameraSimulation simulation(description, optics::read_mask_raster(mask), inputs.run_dir);
  const auto& geometry = simulation.geometry();
  const int w = description.cells_x, h = description.cells_y;
  result.width = w;
  result.height = h;

  analysis::PsfCamera camera;
  camera.width = w;
  camera.height = h;
  camera.tangent_step_x = geometry.direction_tangent_x(1) - geometry.direction_tangent_x(0);
  camera.tangent_step_y = geometry.direction_tangent_y(1) - geometry.direction_tangent_y(0);
  camera.seed = noise.seed + 31;  // the mtf stage's
  std::size_t simulated = 0, reused = 0;
  camera.columns = [&](const std::vector<std::uint64_t>& directions) {
    optics::ColumnCounts counts;
    const auto set = simulation.cached_columns(directions, &counts);
    simulated += counts.simulated;
    reused += counts.reused;
    std::vector<std::vector<float>> columns;
    for (std::size_t k = 0; k < directions.size(); ++k)
      columns.emplace_back(set.columns.begin() + std::ptrdiff_t(k * set.cells),
                           set.columns.begin() + std::ptrdiff_t((k + 1) * set.cells));
    return columns;
  };
  // The noise reference: the on-axis column's power (the largest row sum of a shift-invariant F).
  const std::uint64_t on_axis = std::uint64_t(h / 2) * std::uint64_t(w) + std::uint64_t(w / 2);
  const auto radiometry = optics::camera_radiometry(description.geometry, description.spectrum);
  const auto camera_noise = noise.resolved_for(radiometry);
  const double on_axis_sum = analysis::psf_full_scale_signal(camera.columns({on_axis}).front());
  camera.noise_sigma = camera_noise.sigma_for(on_axis_sum);
  result.noise_sigma = camera.noise_sigma;
  // The direct decoder divides each cell by its flat response: at the centre of a shift-invariant
  // camera that is the on-axis column's sum, so its NETD there is sigma over that sum.
  result.kelvin_per_unit = noise.scene.kelvin_per_unit(description.spectrum, 0.0);
  result.netd.push_back({recon::DecoderKind::direct,
                         camera.noise_sigma / on_axis_sum * result.kelvin_per_unit, 0, 0});
  if (camera_noise.model == recon::NoiseModel::netd && mask.file().has_attribute("/", "lens")) {
    result.lens_f_number =
        io::read_json_attribute(mask, "lens", {"f_number"}).at("f_number").get<double>();
    result.ideal_lens_netd_k = recon::ideal_lens_netd_k(camera_noise.sensor_noise, radiometry,
                                                        result.lens_f_number, noise.scene.zero_k);
    logging::log_info(
        "direct NETD {:.1f} mK; an ideal f/{:g} lens of transmission 1 on these cells: {:.1f} mK "
        "(ratio {:.3f}: one over the lens's effective transmission)",
        1e3 * result.netd.back().centre_k, result.lens_f_number, 1e3 * result.ideal_lens_netd_k,
        result.netd.back().centre_k / result.ideal_lens_netd_k);
  }
  logging::log_info(
      "{} camera {}x{}, direct decoder, {} angles x {} directions, {} noise draws each: {} "
      "columns of F (PSF radius {} cells, {}x{} PSF samples per window)",
      result.design, w, h, config.angles_deg.size(), config.directions.size(), config.repeats,
      analysis::psf_directions(camera, config).size() + 1, config.psf_radius_cells, config.psf_grid,
      config.psf_grid);
  for (const auto& edge : analysis::mtf_edges(config, noise, description.spectrum)) {
    logging::log_info("edge {}", describe(edge));
    for (auto& point : analysis::psf_mtf_against_angle(camera, analysis::with_edge(config, edge))) {
      point.decoder = recon::DecoderKind::direct;
      point.edge = edge;
      result.points.push_back(std::move(point));
    }
  }
  logging::log_info("columns: {} simulated, {} from the column cache", simulated, reused);
  return result;
}

}  // namespace lwir::stages
