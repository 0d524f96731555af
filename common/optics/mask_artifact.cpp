#include "common/optics/mask_artifact.h"

#include <fmt/format.h>

#include <array>
#include <nlohmann/json.hpp>

#include "common/core/errors.h"
#include "common/io/attribute_table.h"

namespace lwir::optics {

namespace {

// mask.h5's scalar root attributes: one table, written and read alike.
struct FileAttributes {
  std::string kind;
  int width_px = 0, height_px = 0;
  double pitch_um = 0, origin_x_um = 0, origin_y_um = 0, cell_pitch_um = 0;
  int cells_x = 0, cells_y = 0;
  double mask_width_um = 0, mask_height_um = 0, mask_distance_um = 0, design_wavelength_um = 0;
  int max_zones = 0;
  double horizontal_fov_deg = 0, vertical_fov_deg = 0;
};
using FileRow = io::AttributeRow<FileAttributes>;
const std::array<FileRow, 16> kFileAttributes{{
    {"kind", &FileAttributes::kind},
    {"width_px", &FileAttributes::width_px},
    {"height_px", &FileAttributes::height_px},
    {"pitch_um", &FileAttributes::pitch_um},
    {"origin_x_um", &FileAttributes::origin_x_um},
    {"origin_y_um", &FileAttributes::origin_y_um},
    {"cell_pitch_um", &FileAttributes::cell_pitch_um},
    {"cells_x", &FileAttributes::cells_x},
    {"cells_y", &FileAttributes::cells_y},
    {"mask_width_um", &FileAttributes::mask_width_um},
    {"mask_height_um", &FileAttributes::mask_height_um},
    {"mask_distance_um", &FileAttributes::mask_distance_um},
    {"design_wavelength_um", &FileAttributes::design_wavelength_um},
    {"max_zones", &FileAttributes::max_zones},
    {"horizontal_fov_deg", &FileAttributes::horizontal_fov_deg},
    {"vertical_fov_deg", &FileAttributes::vertical_fov_deg},
}};

}  // namespace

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
  FileAttributes attributes;
  attributes.kind = config.kind_name();
  attributes.width_px = design.width_px;
  attributes.height_px = design.height_px;
  attributes.pitch_um = design.pitch_um;
  attributes.origin_x_um = -0.5 * design.width_px * design.pitch_um;
  attributes.origin_y_um = -0.5 * design.height_px * design.pitch_um;
  attributes.cell_pitch_um = geometry.cell_pitch_um();
  attributes.cells_x = geometry.width_cells();
  attributes.cells_y = geometry.height_cells();
  attributes.mask_width_um = geometry.mask_width_um();
  attributes.mask_height_um = geometry.mask_height_um();
  attributes.mask_distance_um = g.mask_distance_um;
  attributes.design_wavelength_um = g.design_wavelength_um;
  attributes.max_zones = g.max_zones;
  attributes.horizontal_fov_deg = geometry.horizontal_fov_deg();
  attributes.vertical_fov_deg = geometry.vertical_fov_deg();
  io::write_attributes(file, kFileAttributes, attributes);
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
  FileAttributes attributes;
  io::read_attributes(file, kFileAttributes, attributes);
  MaskSummary summary{attributes.kind,
                      attributes.mask_distance_um,
                      attributes.cell_pitch_um,
                      attributes.mask_width_um,
                      attributes.mask_height_um,
                      attributes.horizontal_fov_deg,
                      attributes.vertical_fov_deg,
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
