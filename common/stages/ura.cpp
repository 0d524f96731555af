#include "common/stages/ura.h"

#include "common/core/errors.h"
#include "common/io/image_io.h"
#include "common/logging/log.h"
#include "common/ura/circulant_operator.h"
#include "common/ura/ura_artifact.h"
#include "common/ura/ura_config.h"

namespace lwir::stages {

void run_ura(cli::StageContext& context) {
  using namespace lwir;
  const ura::UraConfig config = context.parse("ura", ura::parse_ura_config);
  const ura::CodedAperture aperture = ura::build_coded_aperture(config);

  if (aperture.family == ura::ApertureFamily::singer &&
      !ura::has_difference_property(aperture.difference_set))
    throw RuntimeError("Singer construction failed its difference-set check");
  const double decoder_error = ura::decoder_error(aperture);
  if (decoder_error > 1e-9)
    throw RuntimeError(fmt::format("decoder is not exact: max error {:.3g}", decoder_error));
  logging::log_info("{} {}x{}: {} open cells ({:.2f} %), mosaic {}x{}, decoder error {:.2g}",
                    name_of(aperture.family, ura::kApertureFamilyNames), aperture.width,
                    aperture.height, aperture.open_cells(),
                    100.0 * double(aperture.open_cells()) / double(aperture.pattern.size()),
                    2 * aperture.width - 1, 2 * aperture.height - 1, decoder_error);

  const auto cells = ura::mosaic(aperture);
  const std::vector<float> values(cells.begin(), cells.end());
  const auto preview =
      io::grey_image(values, 2 * aperture.width - 1, 2 * aperture.height - 1, 0, 1);
  const int factor = std::max(1, 1024 / (2 * aperture.width - 1));
  io::write_image(context.side_output("ura_mosaic.png").string(),
                  io::upscale_nearest(preview, factor), io::SampleFormat::uint8);
  // The HDF5 artifact is the make target, so it is written last.
  ura::write_ura_artifact(context.output_path(context.stage().artifact).string(), aperture,
                          context.provenance());
}

}  // namespace lwir::stages
