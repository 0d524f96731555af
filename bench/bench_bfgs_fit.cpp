// Benchmark of the U* fit at the paper's size (q = 107, n = 11557): a synthetic F* = D1 U^-1 D2 +
// a b^T plus dense noise (a realistic misfit), fitted from the closed-form start. Baseline in the
// same run: one streaming pass that only reads F* (the floor of any evaluation). Prints seconds
// per evaluation, the ratio, the whole fit's time, the relative error and peak memory.
// With a training-scene count T, also the prior-weighted objective (ustar_scene_objective.h) on T
// random sensor images: seconds per evaluation and its ratio to the Frobenius evaluation.
//   lwir-bench-bfgs-fit [q=107] [max_iterations=100] [terms=1] [decoder=fitted|ura] [scenes=0]
//                       [scene_repeats=3]
#include <fmt/format.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <random>
#include <string>

#include "common/recon/ustar.h"
#include "common/recon/ustar_scene_objective.h"
#include "common/ura/coded_aperture.h"

using namespace lwir;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  setenv("LWIR_PROGRESS", "off", 0);
  const std::uint64_t q = argc > 1 ? std::uint64_t(std::atoll(argv[1])) : 107;
  const int max_iterations = argc > 2 ? std::atoi(argv[2]) : 100;
  const int terms = argc > 3 ? std::atoi(argv[3]) : 1;
  const bool fit_decoder = argc > 4 ? std::string(argv[4]) != "ura" : true;
  const std::size_t scene_count = argc > 5 ? std::size_t(std::atoll(argv[5])) : 0;
  const std::uint64_t v = q * q + q + 1;
  const auto shape = ura::coprime_shape_nearest_aspect(v, 1.4);
  const auto aperture = ura::singer_ura(q, shape.first, shape.second);
  const int w = aperture.width, h = aperture.height;
  const std::size_t n = std::size_t(w) * h;
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> gain(0.5, 1.5);
  std::normal_distribution<double> noise(0, 1e-4);
  std::vector<double> d1(n), d2(n), a(n), b(n);
  for (std::size_t i = 0; i < n; ++i)
    d1[i] = gain(random), d2[i] = gain(random), a[i] = 0.01 * gain(random),
    b[i] = 0.01 * gain(random);
  std::vector<float> fstar(n * n);
  for (int iy = 0; iy < h; ++iy)
    for (int ix = 0; ix < w; ++ix)
      for (int py = 0; py < h; ++py)
        for (int px = 0; px < w; ++px) {
          const std::size_t i = std::size_t(iy) * w + ix, p = std::size_t(py) * w + px;
          const double g = aperture.decoder[std::size_t((py - iy + h) % h) * w + (px - ix + w) % w];
          fstar[i * n + p] = float(d1[i] * g * d2[p] + a[i] * b[p] + noise(random));
        }
  fmt::print("synthetic F* {}x{} (q = {}), {} term(s), decoder {}\n", n, n, q, terms,
             fit_decoder ? "fitted" : "ura");
  auto start = Clock::now();
  double sum = 0;
#pragma omp parallel for reduction(+ : sum) schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    double row = 0;
    for (std::size_t p = 0; p < n; ++p) row += fstar[std::size_t(i) * n + p];
    sum += row;
  }
  const double read_s = std::chrono::duration<double>(Clock::now() - start).count();
  recon::UstarModel model = recon::initial_ustar(fstar, aperture, 3, fit_decoder, terms);
  start = Clock::now();
  std::vector<double> gradient;
  recon::ustar_objective(model, fstar, &gradient, fit_decoder);
  const double evaluation_s = std::chrono::duration<double>(Clock::now() - start).count();
  double scenes_s = 0;
  if (scene_count > 0) {
    recon::TrainingSet set;
    set.count = scene_count;
    for (std::size_t k = 0; k < scene_count * n; ++k) {
      set.sensor.push_back(gain(random));
      set.target.push_back(gain(random));
    }
    const recon::UstarSceneObjective scenes(set, w, h, terms);
    scenes.evaluate(model, &gradient, fit_decoder);  // plans and pages warm
    start = Clock::now();
    const int repeats = argc > 6 ? std::atoi(argv[6]) : 3;
    for (int k = 0; k < repeats; ++k) scenes.evaluate(model, &gradient, fit_decoder);
    scenes_s = std::chrono::duration<double>(Clock::now() - start).count() / repeats;
  }
  recon::UstarConfig config;
  config.max_iterations = max_iterations;
  config.terms = terms;
  config.fit_decoder = fit_decoder;
  recon::UstarFitReport report;
  recon::fit_ustar(fstar, aperture, config, report);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  fmt::print("  baseline: one pass reading F*:   {:.3f} s (checksum {:.3g})\n", read_s, sum);
  fmt::print("  objective + gradient:            {:.3f} s   ratio {:.1f}\n", evaluation_s,
             evaluation_s / read_s);
  if (scene_count > 0)
    fmt::print(
        "  scene objective + gradient, {} scenes: {:.3f} s   ratio {:.2f} to the Frobenius one\n",
        scene_count, scenes_s, scenes_s / evaluation_s);
  fmt::print("  fit: {} iterations, {} evaluations, {:.1f} s (target: under 600 s on 2 cores)\n",
             report.iterations, report.evaluations, report.seconds);
  fmt::print("  relative error ||U* - F*|| / ||F*|| = {:.3e} (start {:.3e})\n",
             report.relative_error,
             report.relative_error * std::sqrt(report.initial_objective / report.objective));
  fmt::print("  peak resident memory: {:.2f} GiB\n", double(usage.ru_maxrss) / (1024.0 * 1024.0));
  return 0;
}
