#include "common/analysis/misalignment_study.h"

#include <cmath>

#include "common/io/atomic_file.h"
#include "common/io/hdf5_file.h"
#include "common/optics/imaging_matrix.h"
#include "common/optics/mask_roll.h"

namespace lwir::analysis {

MisalignmentConfig parse_misalignment_config(config::ConfigNode& node) {
  MisalignmentConfig config;
  if (node.has("offsets_um"))
    config.offsets_um = node.get_number_array("offsets_um", 0, 1e4, 1, 64);
  if (node.has("gap_changes_um"))
    config.gap_changes_um = node.get_number_array("gap_changes_um", -1e4, 1e4, 1, 64);
  if (node.has("rolls_deg")) config.rolls_deg = node.get_number_array("rolls_deg", 0, 45, 1, 64);
  config.tolerance_level = node.get_number("tolerance_level", 0, 1, 0.9);
  node.finish();
  return config;
}

std::vector<float> assembled_imaging_matrix(const optics::GeometryConfig& geometry, int cells_x,
                                            int cells_y, const optics::SpectrumConfig& spectrum,
                                            const optics::SimulationConfig& simulation,
                                            const optics::MaskRaster& raster) {
  const optics::CameraGeometry nominal(geometry, cells_x, cells_y);
  auto assembled_config = geometry;
  assembled_config.mask_distance_um += simulation.gap_change_um;
  const optics::CameraGeometry assembled(assembled_config, cells_x, cells_y);
  const auto plan = optics::plan_simulation(nominal, simulation, optics::spectral_nodes(spectrum));
  const auto rolled = optics::roll_mask(raster, simulation.mask_roll_deg);
  const optics::SensorSimulator simulator(assembled, rolled, plan);
  optics::ColumnSet set;
  const std::size_t n = std::size_t(cells_x) * cells_y;
  set.cells = n;
  for (std::size_t d = 0; d < n; ++d) set.directions.push_back(d);
  set.columns.assign(n * n, 0.0f);
  set.done.assign(n, 0);
  optics::compute_columns(simulator, nominal, simulation.solid_angle_falloff, {}, set);
  std::vector<float> f(n * n);  // columns are direction-major: transpose into F[p][j]
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t p = 0; p < n; ++p) f[p * n + j] = set.columns[j * n + p];
  return f;
}

std::vector<float> cached_imaging_matrix(const std::filesystem::path& cache_path,
                                         const std::string& key, std::size_t n,
                                         const std::function<std::vector<float>()>& simulate,
                                         bool& reused) {
  if (std::filesystem::exists(cache_path)) {
    try {
      const auto file = io::Hdf5File::open_read_only(cache_path.string());
      if (file.has_attribute("/", "key") && file.string_attribute("/", "key") == key &&
          file.shape("/F") == io::Shape{n, n}) {
        reused = true;
        return file.read<float>("/F").data;
      }
    } catch (const std::exception&) {
      // Not a readable cache entry (foreign or damaged file): simulate and replace it.
    }
  }
  reused = false;
  auto f = simulate();
  io::AtomicFile atomic(cache_path);
  {
    auto file = io::Hdf5File::create(atomic.temporary_path().string());
    file.set_attribute("/", "key", key);
    file.write("/F", f, {n, n});
    file.close();
  }
  atomic.commit();
  return f;
}

std::vector<double> lace_target(int width, int height) {
  std::vector<double> image(std::size_t(width) * height, 0.85);  // the hot background
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      // A net of diagonal threads and rings, two cells apart: the curtain of the paper's test.
      const bool thread = (x + y) % 5 == 0 || (x - y + 1000) % 7 == 0;
      const double ring = std::fmod(std::hypot(x - 0.5 * width, y - 0.5 * height), 6.0);
      if (thread || ring < 1.0) image[std::size_t(y) * width + x] = 0.3;
    }
  return image;
}

double first_crossing_below(const std::vector<double>& values, const std::vector<double>& scores,
                            double level) {
  for (std::size_t k = 1; k < scores.size(); ++k)
    if (scores[k] < level && scores[k - 1] >= level)
      return values[k - 1] +
             (values[k] - values[k - 1]) * (scores[k - 1] - level) / (scores[k - 1] - scores[k]);
  return 0;
}

}  // namespace lwir::analysis
