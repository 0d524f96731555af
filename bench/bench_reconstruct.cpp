// Benchmark of reconstruct at the paper's size (127 x 91 cells): U* frames per second through the
// batched FFT operator on one core and on two (two workers, one operator each), for K = 1 and the
// paper config's K = 2, against the dense F* product (float GEMM) in the same run.
//   lwir-bench-reconstruct [frames=4096] [batch=64]
#include <fmt/format.h>
#include <omp.h>

#include <Eigen/Core>
#include <chrono>
#include <random>

#include "common/fft/fft.h"
#include "common/recon/image_quality.h"
#include "common/recon/reconstructor.h"
#include "common/ura/coded_aperture.h"

using namespace lwir;
using Clock = std::chrono::steady_clock;

namespace {

recon::UstarModel random_model(const ura::CodedAperture& aperture, int terms) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> gain(0.5, 1.5);
  recon::UstarModel model;
  model.width = aperture.width;
  model.height = aperture.height;
  model.terms = terms;
  const std::size_t n = model.size();
  for (int m = 0; m < terms; ++m)
    model.decoder.insert(model.decoder.end(), aperture.decoder.begin(), aperture.decoder.end());
  for (std::size_t k = 0; k < terms * n; ++k) {
    model.alpha.push_back(gain(random));
    model.beta.push_back(gain(random));
  }
  for (std::size_t k = 0; k < n; ++k) {
    model.u.push_back(0.01 * gain(random));
    model.v.push_back(0.01 * gain(random));
  }
  return model;
}

// Frames per second reconstructing `frames` frames with `workers` threads, each with its own
// single-threaded operator of `batch` frames.
double ustar_rate(const recon::UstarModel& model, const std::vector<float>& sensors,
                  std::size_t frames, int batch, int workers) {
  const std::size_t n = model.size();
  fft::set_threads(1);
  std::vector<recon::Reconstructor> operators;
  for (int w = 0; w < workers; ++w)
    operators.push_back(recon::Reconstructor::ustar(model, batch, fft::Planning::measure));
  std::vector<float> scenes(sensors.size());
  const std::size_t batches = frames / std::size_t(batch);
  const auto start = Clock::now();
#pragma omp parallel for num_threads(workers) schedule(static)
  for (std::ptrdiff_t b = 0; b < std::ptrdiff_t(batches); ++b)
    operators[std::size_t(omp_get_thread_num())].apply(sensors.data() + std::size_t(b) * batch * n,
                                                       scenes.data() + std::size_t(b) * batch * n,
                                                       batch);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return double(batches * std::size_t(batch)) / seconds;
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t frames = argc > 1 ? std::size_t(std::atoll(argv[1])) : 4096;
  const int batch = argc > 2 ? std::atoi(argv[2]) : 64;
  const auto aperture = ura::singer_ura(107, 127, 91);
  const std::size_t n = std::size_t(aperture.width) * aperture.height;
  std::mt19937_64 random(1);
  std::uniform_real_distribution<float> unit(0, 1);
  std::vector<float> sensors(frames * n);
  for (auto& value : sensors) value = unit(random);
  fmt::print("reconstruct benchmark: 127 x 91 cells (n = {}), {} frames, batch {}\n", n, frames,
             batch);

  // Baseline: the dense F* product on one core (Eigen float GEMM over a batch of frames).
  std::vector<float> fstar(n * n);
  for (auto& value : fstar) value = unit(random) - 0.5f;
  Eigen::setNbThreads(1);
  const auto dense = recon::Reconstructor::dense(fstar, n, batch);
  std::vector<float> scenes(std::size_t(batch) * n);
  const int dense_batches = 4;
  auto start = Clock::now();
  for (int b = 0; b < dense_batches; ++b)
    dense.apply(sensors.data() + std::size_t(b) * batch * n, scenes.data(), batch);
  const double dense_rate =
      double(dense_batches * batch) / std::chrono::duration<double>(Clock::now() - start).count();
  // And frame by frame (a matrix-vector product per frame, as a live camera stream would).
  const auto dense_single = recon::Reconstructor::dense(fstar, n, 1);
  const int single_frames = 20;
  start = Clock::now();
  for (int k = 0; k < single_frames; ++k)
    dense_single.apply(sensors.data() + std::size_t(k) * n, scenes.data(), 1);
  const double single_rate =
      single_frames / std::chrono::duration<double>(Clock::now() - start).count();
  fmt::print("  baseline F* (dense GEMM over batches, 1 core): {:10.1f} frames/s\n", dense_rate);
  fmt::print("  F* frame by frame (GEMV, 1 core):              {:10.1f} frames/s\n", single_rate);

  for (int terms : {1, 2, 3}) {
    const auto model = random_model(aperture, terms);
    ustar_rate(model, sensors, std::size_t(batch) * 2, batch, 1);  // warm-up
    const double one = ustar_rate(model, sensors, frames, batch, 1);
    const double two = ustar_rate(model, sensors, frames, batch, 2);
    fmt::print(
        "  U*, K = {} (1 core):  {:10.1f} frames/s  {:5.0f}x batched F*  {:6.0f}x F* GEMV  "
        "(target >= 5000 frames/s, >= 500x)\n"
        "  U*, K = {} (2 cores): {:10.1f} frames/s  {:5.0f}x batched F*  {:6.0f}x F* GEMV  "
        "{:.2f}x one core\n",
        terms, one, one / dense_rate, one / single_rate, terms, two, two / dense_rate,
        two / single_rate, two / one);
  }
  // Scoring a frame against its truth (reconstruct's stacks, bfgs-fit's quality report): PSNR
  // and SSIM alone against all of score_image (with CW-SSIM), one core.
  std::vector<double> truth(n), estimate(n);
  for (std::size_t p = 0; p < n; ++p) {
    truth[p] = unit(random);
    estimate[p] = truth[p] + 0.1 * (unit(random) - 0.5);
  }
  const int scored = 20;
  start = Clock::now();
  double sink = 0;
  for (int k = 0; k < scored; ++k) {
    const double range = recon::scene_dynamic_range(truth);
    sink += recon::psnr_db(truth, estimate, range) +
            recon::ssim(truth, estimate, aperture.width, aperture.height, range);
  }
  const double ssim_rate = scored / std::chrono::duration<double>(Clock::now() - start).count();
  start = Clock::now();
  for (int k = 0; k < scored; ++k)
    sink += recon::score_image(truth, estimate, aperture.width, aperture.height).cw_ssim;
  const double score_rate = scored / std::chrono::duration<double>(Clock::now() - start).count();
  fmt::print(
      "  scoring against the truth (1 core): PSNR + SSIM {:8.1f} frames/s; with CW-SSIM and "
      "the peak-1 scores {:8.1f} frames/s ({:.1f}x slower) [{:.3g}]\n",
      ssim_rate, score_rate, ssim_rate / score_rate, sink);
  return 0;
}
