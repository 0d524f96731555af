#include "common/recon/quality_report.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <numeric>

#include "common/io/curve_plot.h"
#include "common/io/image_io.h"
#include "common/io/input_files.h"
#include "common/recon/image_quality.h"
#include "common/recon/scenes.h"
#include "common/recon/tikhonov.h"
#include "common/ura/circulant_operator.h"

namespace lwir::recon {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<QualityScene> kaist_scenes(int width, int height, const std::string& root) {
  std::vector<QualityScene> scenes;
  const std::filesystem::path images = std::filesystem::path(root) / "images";
  std::error_code error;
  if (root.empty() || !std::filesystem::is_directory(images, error)) return scenes;
  std::vector<std::filesystem::path> frames;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(images, error))
    if (entry.is_regular_file() && entry.path().parent_path().filename() == "lwir")
      frames.push_back(entry.path());
  std::sort(frames.begin(), frames.end());
  io::note_input_tree(images);  // a frame added or removed there changes the scenes
  for (const auto& path : frames) {
    io::note_input_file(path);
    const auto image = io::read_image(path.string());
    // The lower band of the frame with the sensor's aspect (where the pedestrians are).
    const int band_height = std::min(image.height, image.width * height / width);
    const int top = image.height - band_height;
    std::vector<double> grey(std::size_t(image.width) * band_height);
    for (int y = 0; y < band_height; ++y)
      for (int x = 0; x < image.width; ++x)
        grey[std::size_t(y) * image.width + x] = image.at(top + y, x, 0);
    const auto parent = path.parent_path().parent_path();
    scenes.push_back({"kaist " + parent.parent_path().filename().string() + "/" +
                          parent.filename().string() + "/" + path.stem().string(),
                      resize_area(grey, image.width, band_height, width, height)});
  }
  return scenes;
}

template <class Reconstruct>
MethodScore score(const std::vector<QualityScene>& scenes,
                  const std::vector<std::vector<double>>& sensors, int width, int height,
                  Reconstruct reconstruct) {
  MethodScore method;
  const auto start = Clock::now();
  for (const auto& y : sensors) method.reconstructions.push_back(reconstruct(y));
  method.seconds_per_frame =
      std::chrono::duration<double>(Clock::now() - start).count() / double(sensors.size());
  for (std::size_t t = 0; t < scenes.size(); ++t)
    method.scores.push_back(score_image(scenes[t].truth, method.reconstructions[t], width, height));
  method.mean = mean_scores(method.scores);
  return method;
}

}  // namespace

QualityConfig parse_quality_config(config::ConfigNode& node) {
  QualityConfig config;
  config.kaist_root = node.get_string("kaist_root", {}, config.kaist_root);
  node.finish();
  return config;
}

std::vector<QualityScene> quality_scenes(int width, int height, const std::string& kaist_root,
                                         std::uint64_t seed, int test_scene_count) {
  std::vector<QualityScene> scenes;
  for (auto& scene : make_scenes(width, height, test_scene_count, seed))
    scenes.push_back({scene.name, std::move(scene.values)});
  for (auto& scene : kaist_scenes(width, height, kaist_root)) scenes.push_back(std::move(scene));
  return scenes;
}

QualityReport quality_report(const std::vector<float>& f, const std::vector<float>& fstar,
                             const UstarModel& model, const ura::CodedAperture& aperture,
                             double noise_sigma, std::uint64_t seed,
                             const std::string& kaist_root) {
  const int width = aperture.width, height = aperture.height;
  const std::size_t n = std::size_t(width) * height;
  QualityReport report;
  report.scenes = quality_scenes(width, height, kaist_root, seed);
  const auto product = [n](const std::vector<float>& matrix, const std::vector<double>& x) {
    return dense_product(matrix, n, x);
  };
  const SimulatedCamera camera(f, width, height, noise_sigma, seed);
  std::vector<std::vector<double>> sensors;
  for (std::size_t t = 0; t < report.scenes.size(); ++t)
    sensors.push_back(camera.measure(report.scenes[t].truth, seed + 5000 + t));
  // (a) The plain decoder, with one flat-field gain: U^-1 F 1 should average 1.
  const ura::IdealCodedApertureSystem<double> ideal(aperture);
  const auto decode = [&](const std::vector<double>& y) {
    std::vector<double> x(n);
    ideal.decode(y.data(), x.data());
    return x;
  };
  const auto flat = decode(product(f, std::vector<double>(n, 1.0)));
  const double gain = double(n) / std::accumulate(flat.begin(), flat.end(), 0.0);
  report.decoder_gain = gain;
  report.decoder = score(report.scenes, sensors, width, height, [&](const std::vector<double>& y) {
    auto x = decode(y);
    for (auto& value : x) value *= gain;
    return x;
  });
  // (b) U* through the FFT operator (one frame at a time, as a camera would).
  const UstarOperator ustar(model, 1);
  report.ustar = score(report.scenes, sensors, width, height, [&](const std::vector<double>& y) {
    const std::vector<float> in(y.begin(), y.end());
    std::vector<float> out(n);
    ustar.apply(in.data(), out.data(), 1);
    return std::vector<double>(out.begin(), out.end());
  });
  // (c) The dense F*.
  report.fstar = score(report.scenes, sensors, width, height,
                       [&](const std::vector<double>& y) { return product(fstar, y); });
  return report;
}

void write_contact_sheet(const std::string& path, const QualityReport& report, int width,
                         int height) {
  io::ImageGrid grid;
  grid.title = "Reconstructions of simulated measurements (sigma as configured), shown 0 to 1";
  grid.column_labels = {"truth", "U^-1 (plain decoder)", "U* (fast decoder)", "F* (Tikhonov)"};
  grid.image_width = width;
  grid.image_height = height;
  for (std::size_t r = 0; r < report.scenes.size(); ++r) {
    grid.row_labels.push_back(report.scenes[r].name);
    for (const auto* values : {&report.scenes[r].truth, &report.decoder.reconstructions[r],
                               &report.ustar.reconstructions[r], &report.fstar.reconstructions[r]})
      grid.images.emplace_back(values->begin(), values->end());
  }
  io::write_image_grid(path, grid, std::max(120, std::min(240, 8 * width)));
}

}  // namespace lwir::recon
