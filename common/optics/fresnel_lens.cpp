#include "common/optics/fresnel_lens.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "common/core/errors.h"
#include "common/optics/mask_artifact.h"

namespace lwir::optics {

FresnelLens parse_fresnel_lens(config::ConfigNode& node, const Material& material) {
  FresnelLens lens;
  lens.material = material;
  lens.design_wavelength_um = node.get_number("design_wavelength_um", 0.1, 100.0, 10.0);
  lens.focal_length_um = node.get_number("focal_length_um", 10.0, 1e6);
  lens.clear_aperture_um = node.get_number("clear_aperture_um", 10.0, 1e5);
  lens.conic_constant = node.get_number("conic_constant", -100.0, 100.0, 0.0);
  lens.base_thickness_um = node.get_number("base_thickness_um", 0.0, 1e5, 500.0);
  if (node.has("groove_waves")) {
    node.reject_if_present("groove_depth_um", "give groove_depth_um or groove_waves, not both");
    lens.groove_depth_um =
        lens.whole_wave_groove_um(static_cast<int>(node.get_int("groove_waves", 1, 100000)));
  } else {
    lens.groove_depth_um = node.get_number("groove_depth_um", 0.0, 1e5, 0.0);
  }
  node.finish();
  // A lens of n = 1 has no focal power (R = f (n - 1) = 0: an infinite curvature, NaN sags).
  const double n = material.refractive_index(lens.design_wavelength_um);
  if (!(n - 1 > 1e-3))
    node.fail("design_wavelength_um",
              fmt::format("mask.material {}: n = {:.6g} at {:g} um: a refractive lens needs n > 1 "
                          "(its surface radius is f (n - 1))",
                          material.name, n, lens.design_wavelength_um));
  const double c = 1 / lens.surface_radius_um(), a = 0.5 * lens.clear_aperture_um;
  if (1 - (1 + lens.conic_constant) * c * c * a * a < 0)
    node.fail("clear_aperture_um",
              fmt::format("{} um is wider than the conic surface reaches (R = f (n - 1) = {:.4g} "
                          "um, conic_constant {:g})",
                          lens.clear_aperture_um, lens.surface_radius_um(), lens.conic_constant));
  // The groove count must be a count: beyond 10^7 grooves over the aperture (and beyond any
  // raster that could hold them) a depth is a typing error, and an int would overflow.
  if (lens.groove_depth_um > 0) {
    const double grooves = lens.sag_um(a) / lens.groove_depth_um;
    if (!(grooves <= 1e7))
      node.fail(node.has("groove_waves") ? "groove_waves" : "groove_depth_um",
                fmt::format("{:.4g} um gives {:.4g} grooves over the {:g} um aperture (sag at the "
                            "rim {:.4g} um); at most 10^7",
                            lens.groove_depth_um, grooves, lens.clear_aperture_um, lens.sag_um(a)));
  }
  return lens;
}

double FresnelLens::surface_radius_um() const {
  return focal_length_um * (material.refractive_index(design_wavelength_um) - 1);
}

double FresnelLens::sag_um(double r_um) const {
  const double c = 1 / surface_radius_um();
  const double root = 1 - (1 + conic_constant) * c * c * r_um * r_um;
  if (root < 0)
    throw InternalError(fmt::format(
        "Fresnel lens: radius {:.4g} um lies beyond the conic surface (R {:.4g} um, k {:.3g})",
        r_um, surface_radius_um(), conic_constant));
  return c * r_um * r_um / (1 + std::sqrt(root));
}

double FresnelLens::thickness_um(double r_um) const {
  const double sag = sag_um(r_um);
  if (groove_depth_um <= 0) return base_thickness_um + sag_um(0.5 * clear_aperture_um) - sag;
  const double turns = sag / groove_depth_um;
  return base_thickness_um + groove_depth_um * (1 - (turns - std::floor(turns)));
}

double FresnelLens::whole_wave_groove_um(int waves) const {
  return waves * design_wavelength_um / (material.refractive_index(design_wavelength_um) - 1);
}

nlohmann::json fresnel_lens_json(const FresnelLens& lens) {
  const double n = lens.material.refractive_index(lens.design_wavelength_um);
  const double a = 0.5 * lens.clear_aperture_um;
  return {
      {"focal_length_um", lens.focal_length_um},
      {"clear_aperture_um", lens.clear_aperture_um},
      {"f_number", lens.focal_length_um / lens.clear_aperture_um},
      {"design_wavelength_um", lens.design_wavelength_um},
      {"material", lens.material.name},
      {"material_source", lens.material.source},
      {"refractive_index_at_design", n},
      {"surface_radius_um", lens.surface_radius_um()},
      {"conic_constant", lens.conic_constant},
      {"sag_at_rim_um", lens.sag_um(a)},
      {"groove_depth_um", lens.groove_depth_um},
      {"groove_waves_at_design",
       lens.groove_depth_um > 0 ? lens.groove_depth_um * (n - 1) / lens.design_wavelength_um : 0.0},
      {"grooves",
       lens.groove_depth_um > 0 ? int(std::floor(lens.sag_um(a) / lens.groove_depth_um)) : 0},
      {"base_thickness_um", lens.base_thickness_um}};
}

void fill_fresnel_lens(const FresnelLens& lens, MaskRaster& raster) {
  const std::size_t pixels = std::size_t(raster.width_px) * raster.height_px;
  raster.transmission.assign(pixels, 0);
  raster.thickness_um.assign(pixels, 0);
  raster.model = MaskTransmission{};
  raster.model.profile = true;
  raster.model.material = lens.material;
  const double a = 0.5 * lens.clear_aperture_um;
  for (int iy = 0; iy < raster.height_px; ++iy)
    for (int ix = 0; ix < raster.width_px; ++ix) {
      const double x = (ix + 0.5 - 0.5 * raster.width_px) * raster.pitch_um;
      const double y = (iy + 0.5 - 0.5 * raster.height_px) * raster.pitch_um;
      const double r = std::hypot(x, y);
      if (r > a) continue;
      const std::size_t pixel = std::size_t(iy) * raster.width_px + ix;
      raster.transmission[pixel] = 1;
      raster.thickness_um[pixel] = static_cast<float>(lens.thickness_um(r));
    }
}

}  // namespace lwir::optics
