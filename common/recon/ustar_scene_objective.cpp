#include "common/recon/ustar_scene_objective.h"

#include <algorithm>
#include <complex>
#include <stdexcept>

#include "common/core/errors.h"
#include "common/fft/fft.h"
#include "common/recon/scenes.h"

namespace lwir::recon {

using Complex = std::complex<double>;

namespace {

// out[i] += scale * sum_j term(j, i) over the pairs j, for every i < n. Rows of pairs are read
// contiguously; the sums go per fixed block of pairs and then over the blocks in order, so the
// bits do not depend on the thread count.
template <class Value, class Term>
void sum_over_pairs(bool parallel, std::size_t pairs, std::size_t n, double scale, Value* out,
                    Term&& term) {
  constexpr std::size_t block = 8;
  const std::size_t blocks = (pairs + block - 1) / block;
  std::vector<Value> partial(blocks * n, Value(0));
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t q = 0; q < blocks; ++q) {
    Value* sums = partial.data() + q * n;
    for (std::size_t j = q * block; j < std::min(pairs, (q + 1) * block); ++j)
      for (std::size_t i = 0; i < n; ++i) sums[i] += term(j, i);
  }
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t i = 0; i < n; ++i) {
    Value sum = 0;
    for (std::size_t q = 0; q < blocks; ++q) sum += partial[q * n + i];
    out[i] += scale * sum;
  }
}

}  // namespace

TrainingSet make_training_set(const SimulatedCamera& camera, const std::vector<float>* fstar,
                              std::size_t count, std::uint64_t seed) {
  const std::size_t n = camera.size();
  const auto scenes = make_training_scenes(camera.width(), camera.height(), int(count), seed);
  TrainingSet set;
  set.count = count;
  set.sensor.resize(count * n);
  set.target.resize(count * n);
#pragma omp parallel for schedule(dynamic)
  for (std::size_t t = 0; t < count; ++t) {
    const auto& x = scenes[t].values;
    const auto y = camera.measure(x, seed + 1 + t);
    std::copy(y.begin(), y.end(), set.sensor.begin() + std::ptrdiff_t(t * n));
    const auto target = fstar ? dense_product(*fstar, n, y) : x;
    std::copy(target.begin(), target.end(), set.target.begin() + std::ptrdiff_t(t * n));
  }
  return set;
}

// Scenes 2j and 2j + 1 are the real and imaginary part of pair j: G_m and its transpose have
// real kernels, so they act on both parts separately, and one complex FFT serves two scenes.
struct UstarSceneObjective::Buffers {
  fft::ComplexFft2d<double> pairs, single;
  std::vector<Complex> sensor, target;    // [pairs][n], constant
  mutable std::vector<Complex> spectra;   // [K][pairs][n]: (beta_m .* y)^
  mutable std::vector<Complex> decoded;   // [K][pairs][n]: G_m (beta_m .* y)
  mutable std::vector<Complex> residual;  // [pairs][n]: U* y - t
  mutable std::vector<Complex> work;      // [pairs][n]
  Buffers(int height, int width, std::size_t pair_count)
      : pairs(height, width, int(pair_count)), single(height, width, 1) {}
};

namespace {

// Plans made while this lives use `threads` FFTW threads (then the previous setting returns).
struct PlanThreads {
  int saved;
  explicit PlanThreads(int threads) : saved(fft::threads()) { fft::set_threads(threads); }
  ~PlanThreads() { fft::set_threads(saved); }
};

}  // namespace

UstarSceneObjective::UstarSceneObjective(const TrainingSet& set, int width, int height, int terms)
    : set_(set),
      width_(width),
      height_(height),
      terms_(terms),
      n_(std::size_t(width) * height),
      pairs_((set.count + 1) / 2),
      // Small problems (the demo's 651 cells) run on one thread: there the barriers of ~20
      // parallel loops per evaluation cost more than the work, worse with other processes on
      // the cores.
      parallel_(pairs_ * n_ >= (std::size_t(1) << 19)) {
  {
    const PlanThreads plan_threads(parallel_ ? fft::threads() : 1);
    buffers_ = std::make_unique<Buffers>(height, width, pairs_);
  }
  if (set.count == 0 || set.sensor.size() != set.count * n_ || set.target.size() != set.count * n_)
    throw InternalError("UstarSceneObjective: the training set does not fit the grid");
  auto& b = *buffers_;
  b.sensor.assign(pairs_ * n_, Complex(0));
  b.target.assign(pairs_ * n_, Complex(0));
  for (std::size_t t = 0; t < set.count; ++t)
    for (std::size_t i = 0; i < n_; ++i) {
      const std::size_t at = (t / 2) * n_ + i;
      const Complex unit = t % 2 ? Complex(0, 1) : Complex(1, 0);
      b.sensor[at] += unit * set.sensor[t * n_ + i];
      b.target[at] += unit * set.target[t * n_ + i];
    }
  b.spectra.resize(std::size_t(terms) * pairs_ * n_);
  b.decoded.resize(std::size_t(terms) * pairs_ * n_);
  b.residual.resize(pairs_ * n_);
  b.work.resize(pairs_ * n_);
}

UstarSceneObjective::~UstarSceneObjective() = default;

double UstarSceneObjective::evaluate(const UstarModel& model, std::vector<double>* gradient,
                                     bool fit_decoder) const {
  if (model.width != width_ || model.height != height_ || model.terms != terms_)
    throw InternalError("UstarSceneObjective: the model is for another grid or K");
  // With the unnormalised DFT ^ and real g (as in flat_field_objective): (G w)_i =
  // IDFT(conj(g^) w^)_i / n, (G^T w)_p = IDFT(g^ w^)_p / n, sum_{p-i=k} a_i b_p =
  // IDFT(conj(a^) b^)_k / n.
  auto& b = *buffers_;
  const std::size_t n = n_, pairs = pairs_, size = pairs * n;
  const double inverse_n = 1.0 / double(n);
  std::vector<Complex> kernel(n);
  std::vector<std::vector<Complex>> kernel_spectra(static_cast<std::size_t>(terms_));
  for (int m = 0; m < terms_; ++m) {
    for (std::size_t k = 0; k < n; ++k) kernel[k] = model.decoder[std::size_t(m) * n + k];
    kernel_spectra[std::size_t(m)].resize(n);
    b.single.forward(kernel.data(), kernel_spectra[std::size_t(m)].data());
  }
  // v . y_t of each pair: real part scene 2j, imaginary part scene 2j + 1.
  std::vector<Complex> vy(pairs), ur(pairs);
#pragma omp parallel for schedule(static) if (parallel_)
  for (std::size_t j = 0; j < pairs; ++j) {
    Complex sum = 0;
    for (std::size_t p = 0; p < n; ++p) sum += model.v[p] * b.sensor[j * n + p];
    vy[j] = sum;
  }
  for (int m = 0; m < terms_; ++m) {
    Complex* spectra = b.spectra.data() + std::size_t(m) * size;
    Complex* decoded = b.decoded.data() + std::size_t(m) * size;
    const double* beta = model.beta.data() + std::size_t(m) * n;
    const Complex* g = kernel_spectra[std::size_t(m)].data();
#pragma omp parallel for schedule(static) if (parallel_)
    for (std::size_t j = 0; j < pairs; ++j)
      for (std::size_t p = 0; p < n; ++p) spectra[j * n + p] = beta[p] * b.sensor[j * n + p];
    b.pairs.forward(spectra, spectra);
#pragma omp parallel for schedule(static) if (parallel_)
    for (std::size_t j = 0; j < pairs; ++j)
      for (std::size_t k = 0; k < n; ++k)
        decoded[j * n + k] = std::conj(g[k]) * spectra[j * n + k] * inverse_n;
    b.pairs.inverse(decoded, decoded);
  }
  double value = 0;
#pragma omp parallel for schedule(static) reduction(+ : value) if (parallel_)
  for (std::size_t j = 0; j < pairs; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      Complex r = model.u[i] * vy[j] - b.target[j * n + i];
      for (int m = 0; m < terms_; ++m)
        r += model.alpha[std::size_t(m) * n + i] * b.decoded[std::size_t(m) * size + j * n + i];
      b.residual[j * n + i] = r;
      value += std::norm(r);
    }
  const double scale = 1.0 / double(set_.count);
  if (!gradient) return scale * value;

  const UstarLayout layout = ustar_layout(model, fit_decoder);
  if (gradient->size() != layout.count())
    throw InternalError("UstarSceneObjective: gradient has the wrong layout");
  double* grad = gradient->data();
  const double c = 2 * scale;
  // Re(a conj(z)) sums the products of the real parts (scene 2j) and imaginary parts (2j + 1).
  const auto pair_dot = [](Complex a, Complex z) { return (a * std::conj(z)).real(); };
  const Complex* residual = b.residual.data();
  const Complex* sensor = b.sensor.data();
#pragma omp parallel for schedule(static) if (parallel_)
  for (std::size_t j = 0; j < pairs; ++j) {
    Complex sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += model.u[i] * residual[j * n + i];
    ur[j] = sum;
  }
  sum_over_pairs<double>(
      parallel_, pairs, n, c, grad + layout.u(),
      [&](std::size_t j, std::size_t i) { return pair_dot(residual[j * n + i], vy[j]); });
  sum_over_pairs<double>(
      parallel_, pairs, n, c, grad + layout.v(),
      [&](std::size_t j, std::size_t i) { return pair_dot(sensor[j * n + i], ur[j]); });
  std::vector<Complex> correlation(n);
  for (int m = 0; m < terms_; ++m) {
    const Complex* spectra = b.spectra.data() + std::size_t(m) * size;
    const Complex* decoded = b.decoded.data() + std::size_t(m) * size;
    const double* alpha = model.alpha.data() + std::size_t(m) * n;
    const Complex* g = kernel_spectra[std::size_t(m)].data();
    Complex* work = b.work.data();
    sum_over_pairs<double>(parallel_, pairs, n, c, grad + layout.alpha(m),
                           [&](std::size_t j, std::size_t i) {
                             return pair_dot(residual[j * n + i], decoded[j * n + i]);
                           });
    // work = (alpha_m .* R)^
#pragma omp parallel for schedule(static) if (parallel_)
    for (std::size_t j = 0; j < pairs; ++j)
      for (std::size_t i = 0; i < n; ++i) work[j * n + i] = alpha[i] * residual[j * n + i];
    b.pairs.forward(work, work);
    if (fit_decoder) {
      // dJ/dg_k = 2 sum_t sum_{p-i=k} (alpha R_t)_i (beta y_t)_p; for pairs the real part of
      // conj(a^) b^ summed over pairs is the sum over both scenes (the cross terms are imaginary).
      std::fill(correlation.begin(), correlation.end(), Complex(0));
      sum_over_pairs<Complex>(parallel_, pairs, n, 1.0, correlation.data(),
                              [&](std::size_t j, std::size_t k) {
                                return std::conj(work[j * n + k]) * spectra[j * n + k];
                              });
      b.single.inverse(correlation.data(), correlation.data());
      for (std::size_t k = 0; k < n; ++k)
        grad[layout.decoder(m) + k] += c * correlation[k].real() * inverse_n;
    }
    // work = G_m^T (alpha_m .* R); dJ/dbeta_m[p] = 2 sum_t y_t[p] work_t[p].
#pragma omp parallel for schedule(static) if (parallel_)
    for (std::size_t j = 0; j < pairs; ++j)
      for (std::size_t k = 0; k < n; ++k) work[j * n + k] *= g[k] * inverse_n;
    b.pairs.inverse(work, work);
    sum_over_pairs<double>(
        parallel_, pairs, n, c, grad + layout.beta(m),
        [&](std::size_t j, std::size_t p) { return pair_dot(work[j * n + p], sensor[j * n + p]); });
  }
  return scale * value;
}

std::vector<double> UstarSceneObjective::curvature(const UstarModel& model,
                                                   bool fit_decoder) const {
  evaluate(model, nullptr, fit_decoder);  // fills decoded_m = G_m (beta_m .* y)
  auto& b = *buffers_;
  const std::size_t n = n_, pairs = pairs_, size = pairs * n;
  const double c = 2.0 / double(set_.count), inverse_n = 1.0 / double(n);
  const UstarLayout layout = ustar_layout(model, fit_decoder);
  std::vector<double> result(layout.count(), 0.0);
  // d(U* y_t)_i / d alpha_m[i] = decoded_m,t[i]; / d u_i = v . y_t; / d v_p = u_i y_t[p];
  // / d beta_m[p] = alpha_m[i] g_m[p - i] y_t[p]; / d g_m[k] = alpha_m[i] (beta_m y_t)_{i+k}.
  std::vector<double> sensor_power(n, 0.0);  // sum_t y_t[p]^2
  sum_over_pairs<double>(
      parallel_, pairs, n, 1.0, sensor_power.data(),
      [&](std::size_t j, std::size_t p) { return std::norm(b.sensor[j * n + p]); });
  double vy_power = 0, u_power = 0;
  for (std::size_t t = 0; t < set_.count; ++t) {
    double vy = 0;
    for (std::size_t p = 0; p < n; ++p) vy += model.v[p] * set_.sensor[t * n + p];
    vy_power += vy * vy;
  }
  for (double value : model.u) u_power += value * value;
  for (std::size_t i = 0; i < n; ++i) {
    result[layout.u() + i] = c * vy_power;
    result[layout.v() + i] = c * u_power * sensor_power[i];
  }
  // Cyclic correlations by FFT: (G^T w)_p = IDFT(a^ w^)/n, sum_i a_i w_{i+k} = IDFT(conj(a^) w^)/n.
  const auto spectrum = [&](const std::vector<double>& values) {
    std::vector<Complex> out(values.begin(), values.end());
    b.single.forward(out.data(), out.data());
    return out;
  };
  const auto idft_real = [&](std::vector<Complex> values) {
    b.single.inverse(values.data(), values.data());
    std::vector<double> out(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = values[k].real() * inverse_n;
    return out;
  };
  for (int m = 0; m < terms_; ++m) {
    const std::size_t offset = std::size_t(m) * n;
    const Complex* decoded = b.decoded.data() + std::size_t(m) * size;
    std::vector<double> alpha_curvature(n, 0.0);
    sum_over_pairs<double>(
        parallel_, pairs, n, c, alpha_curvature.data(),
        [&](std::size_t j, std::size_t i) { return std::norm(decoded[j * n + i]); });
    std::copy(alpha_curvature.begin(), alpha_curvature.end(),
              result.begin() + std::ptrdiff_t(layout.alpha(m)));
    std::vector<double> alpha2(n), g2(n), weighted(n);
    for (std::size_t k = 0; k < n; ++k) {
      alpha2[k] = model.alpha[offset + k] * model.alpha[offset + k];
      g2[k] = model.decoder[offset + k] * model.decoder[offset + k];
      weighted[k] = model.beta[offset + k] * model.beta[offset + k] * sensor_power[k];
    }
    const auto alpha2_spectrum = spectrum(alpha2);
    const auto g2_spectrum = spectrum(g2);
    std::vector<Complex> product(n);
    for (std::size_t k = 0; k < n; ++k) product[k] = g2_spectrum[k] * alpha2_spectrum[k];
    const auto spread = idft_real(product);  // sum_i alpha_i^2 g_{p-i}^2
    for (std::size_t p = 0; p < n; ++p)
      result[layout.beta(m) + p] = c * sensor_power[p] * std::max(spread[p], 0.0);
    if (fit_decoder) {
      const auto weighted_spectrum = spectrum(weighted);
      for (std::size_t k = 0; k < n; ++k)
        product[k] = std::conj(alpha2_spectrum[k]) * weighted_spectrum[k];
      const auto correlation = idft_real(product);
      for (std::size_t k = 0; k < n; ++k)
        result[layout.decoder(m) + k] = c * std::max(correlation[k], 0.0);
    }
  }
  return result;
}

}  // namespace lwir::recon
