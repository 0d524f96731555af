// Benchmark of the tikhonov stage's numerics at a given size (default the paper's n = 11557):
// SVD (LAPACK dgesdd on OpenBLAS), the mu sweep and the assembly of F*. F here is synthetic: the
// ideal URA camera of the paper (q = 107) times a smooth gain plus a small dense perturbation, so
// that the spectrum decays like a simulated F's. Baseline in the same run: one n x n x n dgemm,
// the floor of any dense method. Prints seconds, ratios and peak memory.
//   lwir-bench-tikhonov [q=107]
#include <cblas.h>
#include <fmt/format.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <random>

#include "common/recon/scenes.h"
#include "common/recon/tikhonov.h"
#include "common/ura/coded_aperture.h"
#include "common/ura/number_theory.h"

using namespace lwir;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const std::uint64_t q = argc > 1 ? std::uint64_t(std::atoll(argv[1])) : 107;
  const std::uint64_t v = q * q + q + 1;
  const auto shape = ura::coprime_shape_nearest_aspect(v, 1.4);
  const auto aperture = ura::singer_ura(q, shape.first, shape.second);
  const int w = aperture.width, h = aperture.height;
  const std::size_t n = std::size_t(w) * h;
  recon::DenseMatrix f{n, n, std::vector<double>(n * n)};
  std::mt19937_64 random(1);
  std::normal_distribution<double> normal;
  for (std::size_t p = 0; p < n; ++p) {
    const int px = int(p % w), py = int(p / w);
    const double gain =
        0.5 + 0.5 * std::cos(0.01 * (px - w / 2.0)) * std::cos(0.01 * (py - h / 2.0));
    for (std::size_t i = 0; i < n; ++i) {
      const int ix = int(i % w), iy = int(i / w);
      f.values[p * n + i] =
          gain * aperture.pattern[std::size_t((py - iy + h) % h) * w + (px - ix + w) % w] +
          1e-3 * normal(random);
    }
  }
  fmt::print("synthetic F {}x{} (q = {}, {}x{} cells)\n", n, n, q, w, h);
  const int size = int(n);
  auto start = Clock::now();
  {
    std::vector<double> c(n * n);
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, size, size, size, 1.0, f.values.data(),
                size, f.values.data(), size, 0.0, c.data(), size);
  }
  const double gemm_s = std::chrono::duration<double>(Clock::now() - start).count();
  start = Clock::now();
  const double full_scale = recon::full_scale_signal(f);
  const auto svd = recon::singular_value_decomposition(std::move(f));
  const double svd_s = std::chrono::duration<double>(Clock::now() - start).count();
  std::vector<std::vector<double>> scenes;
  for (const auto& scene : recon::make_scenes(w, h, 12, 1)) scenes.push_back(scene.values);
  std::vector<double> mu;
  for (int i = 0; i < 49; ++i)
    mu.push_back(svd.s[0] * svd.s[0] * std::pow(10.0, -9 + 9.0 * i / 48));
  start = Clock::now();
  const auto sweep = recon::sweep_mu(svd, scenes, 0.0014 * full_scale, 7, mu);
  const double sweep_s = std::chrono::duration<double>(Clock::now() - start).count();
  start = Clock::now();
  const auto fstar = recon::tikhonov_inverse(svd, mu[24]);
  const double inverse_s = std::chrono::duration<double>(Clock::now() - start).count();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  fmt::print("  baseline dgemm n^3:  {:8.1f} s\n", gemm_s);
  fmt::print("  SVD (dgesdd):        {:8.1f} s   ratio {:.2f}\n", svd_s, svd_s / gemm_s);
  fmt::print("  mu sweep (49 x 12):  {:8.1f} s\n", sweep_s);
  fmt::print("  F* assembly:         {:8.1f} s   ratio {:.2f}\n", inverse_s, inverse_s / gemm_s);
  fmt::print("  total tikhonov:      {:8.1f} s (target: under 900 s on 2 cores)\n",
             svd_s + sweep_s + inverse_s);
  fmt::print("  peak resident memory: {:.2f} GiB (target: under 10)\n",
             double(usage.ru_maxrss) / (1024.0 * 1024.0));
  return fstar.empty();
}
