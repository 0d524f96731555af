// Benchmark of kaist-synth at the paper's size (127 x 91 cells, two crops per 640 x 512 frame
// pair): per batch of frames, the JPEG decoding of both images (the baseline: the bound),
// the crop/resize + F x + noise + U* work, and the PNG/EXR writing; frames per second on all
// cores and the projected time for the whole KAIST set (95,000 frame pairs).
//   lwir-bench-kaist-synth [frames=128]
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <random>

#include "common/cli/stage_main.h"
#include "common/io/image_io.h"
#include "common/kaist/kaist_layout.h"
#include "common/kaist/sample_generator.h"
#include "common/kaist/synth_config.h"
#include "common/kaist/synth_crops.h"
#include "common/recon/reconstructor.h"
#include "common/ura/coded_aperture.h"

using namespace lwir;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  setenv("LWIR_PROGRESS", "off", 0);
  cli::keep_freed_memory_for_reuse();  // as every stage does
  const int frames = argc > 1 ? std::atoi(argv[1]) : 128;
  const int batch = 32;  // the configs' kaist_synth.batch
  const fs::path root = fs::temp_directory_path() / fmt::format("lwir-bench-kaist-{}", getpid());
  kaist::SampleConfig sample;
  sample.sets = {6};
  sample.frames_per_video = frames;
  kaist::write_kaist_sample(root.string(), sample, 1);
  const auto files = kaist::find_frames(root.string());
  const int width = 127, height = 91;
  const std::size_t n = std::size_t(width) * height;
  std::mt19937_64 random(2);
  std::uniform_real_distribution<float> unit(0, 1);
  std::vector<float> f(n * n);
  for (auto& value : f) value = unit(random) * 0.01f;
  const auto aperture = ura::singer_ura(107, width, height);
  // A one-term U* costs what any one-term model costs: the plain decoder is one.
  const auto ustar = recon::Reconstructor::decoder(aperture, 1.0, 2 * batch);
  kaist::SynthOptics optics{recon::SimulatedCamera(f, width, height, 0.01, 1), &ustar, nullptr};
  fmt::print(
      "kaist-synth benchmark: {} frame pairs of 640 x 512 JPEG in batches of {}, 2 crops "
      "each, 127 x 91\n",
      files.size(), batch);
  const kaist::SynthConfig config;
  double decode_s = 0, synth_s = 0, write_s = 0;
  for (std::size_t first = 0; first < files.size(); first += std::size_t(batch)) {
    const std::size_t count = std::min(std::size_t(batch), files.size() - first);
    auto start = Clock::now();
    std::vector<io::Image> visible(count), lwir(count);
#pragma omp parallel for schedule(dynamic)
    for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(count); ++k) {
      visible[std::size_t(k)] = io::read_image(files[first + std::size_t(k)].visible, 3);
      lwir[std::size_t(k)] = io::read_image(files[first + std::size_t(k)].lwir, 1);
    }
    decode_s += std::chrono::duration<double>(Clock::now() - start).count();
    std::vector<kaist::CropJob> jobs;
    for (std::size_t k = 0; k < count; ++k) {
      const auto crops = kaist::frame_crops(config, 640, 512, width, height);
      for (int c = 0; c < 2; ++c)
        jobs.push_back({&visible[k], &lwir[k], crops[std::size_t(c)], files[first + k].id, c});
    }
    start = Clock::now();
    const auto results = kaist::synthesize_crops(jobs, optics);
    synth_s += std::chrono::duration<double>(Clock::now() - start).count();
    start = Clock::now();
#pragma omp parallel for schedule(dynamic)
    for (std::ptrdiff_t c = 0; c < std::ptrdiff_t(results.size()); ++c) {
      const auto& result = results[std::size_t(c)];
      const fs::path base = root / "out" / std::to_string(first) / std::to_string(c);
      const auto rename_only = io::Durability::rename_only;
      io::write_image((base / "visible.png").string(), {width, height, 3, result.visible_rgb},
                      io::SampleFormat::uint8, rename_only);
      io::write_image((base / "lwir.png").string(), {width, height, 1, result.lwir},
                      io::SampleFormat::uint8, rename_only);
      io::write_image((base / "lensless.png").string(), {width, height, 1, result.lensless},
                      io::SampleFormat::uint8, rename_only);
      io::write_image((base / "lensless.exr").string(), {width, height, 1, result.lensless},
                      io::SampleFormat::float32, rename_only);
    }
    write_s += std::chrono::duration<double>(Clock::now() - start).count();
  }
  fs::remove_all(root);

  const double pairs = double(files.size()), total = decode_s + synth_s + write_s;
  fmt::print("  baseline: JPEG decoding of both images   {:8.1f} frame pairs/s\n",
             pairs / decode_s);
  fmt::print(
      "  crops + F x + noise + U*                 {:8.1f} frame pairs/s  ({:.2f}x decoding)\n",
      pairs / synth_s, decode_s / synth_s);
  fmt::print(
      "  writing PNG + EXR outputs                {:8.1f} frame pairs/s  ({:.2f}x decoding)\n",
      pairs / write_s, decode_s / write_s);
  fmt::print("  all                                      {:8.1f} frame pairs/s\n", pairs / total);
  fmt::print("  projected for 95,000 frame pairs: {:.1f} min (target: under 30 min on 2 cores)\n",
             95000.0 / (pairs / total) / 60.0);
  return 0;
}
