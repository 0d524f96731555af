#include "common/optics/mask_artifact.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "common/core/errors.h"

namespace lwir::optics {

std::string mask_report_json(const MaskReport& report) {
  const nlohmann::json json = {
      {"elements", report.elements},
      {"overlapping_elements", report.overlapping_elements},
      {"contested_area_mm2", report.contested_area_mm2},
      {"contested_pixels_reassigned", report.contested_pixels_reassigned},
      {"total_focused_light_alone_mm2", report.total_focused_light_alone_mm2},
      {"total_focused_light_first_come_mm2", report.total_focused_light_first_come_mm2},
      {"total_focused_light_resolved_mm2", report.total_focused_light_resolved_mm2},
      {"total_focused_light_final_mm2", report.total_focused_light_final_mm2},
      {"spread_before",
       {{"max_over_min", report.spread_before.max_over_min},
        {"coefficient_of_variation", report.spread_before.coefficient_of_variation}}},
      {"spread_after",
       {{"max_over_min", report.spread_after.max_over_min},
        {"coefficient_of_variation", report.spread_after.coefficient_of_variation}}},
      {"equalisation_steps", report.equalisation_steps},
      {"equalisation_reached_tolerance", report.equalisation_reached_tolerance},
      {"equalisation_target", report.equalisation_target},
      {"plates_reduced", report.plates_reduced},
      {"plates_at_cap", report.plates_at_cap},
      {"open_fraction", report.open_fraction},
  };
  return json.dump();
}

void write_mask_artifact(const std::string& path, const MaskDesign& design,
                         const CameraGeometry& geometry, const MaskConfig& config,
                         io::Provenance provenance) {
  io::ArtifactWriter writer(path, std::move(provenance));
  writer.write("/transmission", design.transmission,
               {std::uint64_t(design.height_px), std::uint64_t(design.width_px)},
               io::DatasetOptions{{256, 256}, 4});
  if (!design.thickness_um.empty())
    writer.write("/thickness_um", design.thickness_um,
                 {std::uint64_t(design.height_px), std::uint64_t(design.width_px)},
                 io::DatasetOptions{{256, 256}, 4});
  const auto& elements = design.elements;
  const std::uint64_t n = elements.size();
  const auto column = [&](auto member) {
    using Value = std::decay_t<decltype(elements.front().*member)>;
    std::vector<Value> values;
    for (const auto& element : elements) values.push_back(element.*member);
    return values;
  };
  const auto pairs = [&](double MaskElement::*first, double MaskElement::*second) {
    std::vector<double> values;
    for (const auto& element : elements) {
      values.push_back(element.*first);
      values.push_back(element.*second);
    }
    return values;
  };
  std::vector<double> axes;
  for (const auto& element : elements)
    axes.insert(axes.end(), element.axis.begin(), element.axis.end());
  writer.write("/elements/cell_x", column(&MaskElement::cell_x), {n});
  writer.write("/elements/cell_y", column(&MaskElement::cell_y), {n});
  writer.write("/elements/centre_um", pairs(&MaskElement::centre_x_um, &MaskElement::centre_y_um),
               {n, 2});
  writer.write("/elements/focus_um", pairs(&MaskElement::focus_x_um, &MaskElement::focus_y_um),
               {n, 2});
  writer.write("/elements/axis", axes, {n, 3});
  writer.write("/elements/zones", column(&MaskElement::zones), {n});
  writer.write("/elements/reduction_steps", column(&MaskElement::reduction_steps), {n});
  writer.write("/elements/outer_limit_um", column(&MaskElement::outer_limit_um), {n});
  writer.write("/elements/outer_a_um", column(&MaskElement::outer_a_um), {n});
  writer.write("/elements/outer_b_um", column(&MaskElement::outer_b_um), {n});
  writer.write("/elements/outer_phi_rad", column(&MaskElement::outer_phi_rad), {n});
  writer.write("/elements/intensity_alone", column(&MaskElement::intensity_alone), {n});
  writer.write("/elements/intensity_resolved", column(&MaskElement::intensity_resolved), {n});
  writer.write("/elements/intensity", column(&MaskElement::intensity), {n});
  writer.write("/elements/contested_area_um2", column(&MaskElement::contested_area_um2), {n});
  writer.write("/elements/open_area_um2", column(&MaskElement::open_area_um2), {n});

  auto& file = writer.file();
  const auto& g = geometry.config();
  file.set_attribute("/", "kind", config.kind_name());
  file.set_attribute("/", "width_px", std::int64_t(design.width_px));
  file.set_attribute("/", "height_px", std::int64_t(design.height_px));
  file.set_attribute("/", "pitch_um", design.pitch_um);
  file.set_attribute("/", "origin_x_um", -0.5 * design.width_px * design.pitch_um);
  file.set_attribute("/", "origin_y_um", -0.5 * design.height_px * design.pitch_um);
  file.set_attribute("/", "cell_pitch_um", geometry.cell_pitch_um());
  file.set_attribute("/", "cells_x", std::int64_t(geometry.width_cells()));
  file.set_attribute("/", "cells_y", std::int64_t(geometry.height_cells()));
  file.set_attribute("/", "mask_width_um", geometry.mask_width_um());
  file.set_attribute("/", "mask_height_um", geometry.mask_height_um());
  file.set_attribute("/", "mask_distance_um", g.mask_distance_um);
  file.set_attribute("/", "design_wavelength_um", g.design_wavelength_um);
  file.set_attribute("/", "max_zones", std::int64_t(g.max_zones));
  file.set_attribute("/", "horizontal_fov_deg", geometry.horizontal_fov_deg());
  file.set_attribute("/", "vertical_fov_deg", geometry.vertical_fov_deg());
  file.set_attribute("/", "report", mask_report_json(design.report));
  // Only a phase mask has it (an amplitude mask.h5 is what it was); as a dataset too, so the
  // data hash that keys F's checkpoints and column cache covers the etch depth and material.
  if (const auto model = mask_transmission(config, geometry); model.phase || model.profile)
    io::write_json_attribute(writer, "phase_element", model.to_json());
  if (config.is_lens()) io::write_json_attribute(writer, "lens", fresnel_lens_json(config.lens));
  writer.commit();
}

MaskRaster read_mask_raster(const io::InputArtifact& artifact) {
  MaskRaster raster;
  const auto& file = artifact.file();
  raster.width_px = static_cast<int>(file.int_attribute("/", "width_px"));
  raster.height_px = static_cast<int>(file.int_attribute("/", "height_px"));
  raster.pitch_um = file.double_attribute("/", "pitch_um");
  raster.transmission = artifact
                            .read<std::uint8_t>("/transmission", {std::uint64_t(raster.height_px),
                                                                  std::uint64_t(raster.width_px)})
                            .data;
  if (artifact.file().exists("/phase_element"))
    raster.model = MaskTransmission::from_json(io::read_json_value(artifact, "phase_element"),
                                               artifact.record().path);
  if (raster.model.profile)
    raster.thickness_um = artifact
                              .read<float>("/thickness_um", {std::uint64_t(raster.height_px),
                                                             std::uint64_t(raster.width_px)})
                              .data;
  return raster;
}

MaskTransmission mask_transmission(const MaskConfig& config, const CameraGeometry& geometry) {
  MaskTransmission model;
  if (config.is_lens()) {
    model.profile = true;
    model.material = config.lens.material;
    return model;
  }
  if (config.transmission != Transmission::phase) return model;
  model.phase = true;
  model.material = config.material;
  model.substrate_thickness_um = config.substrate_thickness_um;
  model.etch_depth_um =
      config.etch_depth_um > 0
          ? config.etch_depth_um
          : pi_step_etch_depth_um(config.material, geometry.config().design_wavelength_um);
  return model;
}

MaskFoci read_mask_foci(const io::InputArtifact& artifact) {
  MaskFoci foci;
  foci.axis = artifact.read<double>("/elements/axis", {0, 3}).data;
  if (foci.count() == 0) throw RuntimeError(artifact.record().path + ": the mask has no elements");
  foci.focus_um = artifact.read<double>("/elements/focus_um", {foci.count(), 2}).data;
  return foci;
}

MaskSummary read_mask_summary(const io::InputArtifact& artifact) {
  const auto& file = artifact.file();
  MaskSummary summary{file.string_attribute("/", "kind"),
                      file.double_attribute("/", "mask_distance_um"),
                      file.double_attribute("/", "cell_pitch_um"),
                      file.double_attribute("/", "mask_width_um"),
                      file.double_attribute("/", "mask_height_um"),
                      file.double_attribute("/", "horizontal_fov_deg"),
                      file.double_attribute("/", "vertical_fov_deg"),
                      ""};
  if (file.exists("/phase_element")) {
    const auto element = MaskTransmission::from_json(io::read_json_value(artifact, "phase_element"),
                                                     artifact.record().path);
    summary.transmission = element.describe();
  }
  return summary;
}

std::string MaskSummary::design_label() const {
  return transmission.empty() ? kind : fmt::format("{} ({})", kind, transmission);
}

}  // namespace lwir::optics
