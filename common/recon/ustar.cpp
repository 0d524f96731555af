// Long on purpose (about 530 lines): the U* operator (paper eq. 3), its parameter layout, its
// gradient and the L-BFGS fit, which share the FFT plans and the layout and are tested together.
#include "common/recon/ustar.h"

#include <LBFGS.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <numeric>
#include <stdexcept>

#include "common/core/errors.h"
#include "common/logging/progress.h"
#include "common/recon/ustar_scene_objective.h"

namespace lwir::recon {

UstarConfig parse_ustar_config(config::ConfigNode& node) {
  UstarConfig config;
  config.objective = node.get_string("objective", {"frobenius", "scenes"}, "frobenius") == "scenes"
                         ? UstarObjective::scenes
                         : UstarObjective::frobenius;
  config.scene_target = node.get_string("scene_target", {"truth", "fstar"}, "truth") == "fstar"
                            ? SceneTarget::fstar
                            : SceneTarget::truth;
  config.training_scenes = static_cast<int>(node.get_int("training_scenes", 2, 100000, 256));
  config.flat_field_weight = node.get_number("flat_field_weight", 0.0, 1e6, 1.0);
  config.terms = static_cast<int>(node.get_int("terms", 1, 8, 1));
  config.fit_decoder = node.get_string("decoder", {"ura", "fitted"}, "fitted") == "fitted";
  config.max_iterations = static_cast<int>(node.get_int("max_iterations", 1, 100000, 500));
  config.gradient_tolerance = node.get_number("gradient_tolerance", 1e-16, 1.0, 1e-10);
  config.history = static_cast<int>(node.get_int("history", 1, 100, 10));
  config.initial_alternations = static_cast<int>(node.get_int("initial_alternations", 0, 100, 3));
  node.finish();
  return config;
}

UstarLayout ustar_layout(const UstarModel& model, bool fit_decoder) {
  return UstarLayout{model.size(), model.terms, fit_decoder};
}

std::vector<double> pack_ustar(const UstarModel& model, const UstarLayout& layout) {
  std::vector<double> parameters(layout.count());
  const std::size_t kn = std::size_t(layout.terms) * layout.n;
  std::copy_n(model.alpha.begin(), kn, parameters.begin() + std::ptrdiff_t(layout.alpha(0)));
  std::copy_n(model.beta.begin(), kn, parameters.begin() + std::ptrdiff_t(layout.beta(0)));
  std::copy_n(model.u.begin(), layout.n, parameters.begin() + std::ptrdiff_t(layout.u()));
  std::copy_n(model.v.begin(), layout.n, parameters.begin() + std::ptrdiff_t(layout.v()));
  if (layout.fit_decoder)
    std::copy_n(model.decoder.begin(), kn, parameters.begin() + std::ptrdiff_t(layout.decoder(0)));
  return parameters;
}

void unpack_ustar(const double* parameters, const UstarLayout& layout, UstarModel& model) {
  const std::size_t kn = std::size_t(layout.terms) * layout.n;
  std::copy_n(parameters + layout.alpha(0), kn, model.alpha.begin());
  std::copy_n(parameters + layout.beta(0), kn, model.beta.begin());
  std::copy_n(parameters + layout.u(), layout.n, model.u.begin());
  std::copy_n(parameters + layout.v(), layout.n, model.v.begin());
  if (layout.fit_decoder) std::copy_n(parameters + layout.decoder(0), kn, model.decoder.begin());
}

namespace {

// Visits row i of a BCCB operator as contiguous runs: entries p0 .. p0 + length - 1 use the
// flattened decoder indices k0 .. k0 + length - 1, k = ((py - iy) mod s, (px - ix) mod r), so
// that G_m[i][p] = g_m[k]. visit(p0, k0, length); two runs per sensor row.
template <class Visit>
void for_each_run(const UstarModel& model, int i, Visit&& visit) {
  const int w = model.width, h = model.height;
  const int ix = i % w, iy = i / w;
  for (int py = 0; py < h; ++py) {
    const int g_offset = ((py - iy + h) % h) * w;
    const int base = py * w;
    if (ix > 0) visit(base, g_offset + w - ix, ix);  // px < ix wraps around
    visit(base + ix, g_offset, w - ix);
  }
}

// The same entries one by one: visit(p, k).
template <class Visit>
void for_each_entry(const UstarModel& model, int i, Visit&& visit) {
  for_each_run(model, i, [&](int p0, int k0, int length) {
    for (int t = 0; t < length; ++t) visit(p0 + t, k0 + t);
  });
}

// Pointers to term m's arrays, for the inner loops.
struct TermView {
  const double *alpha, *beta, *g;
};
std::vector<TermView> term_views(const UstarModel& model) {
  std::vector<TermView> views;
  const std::size_t n = model.size();
  for (int m = 0; m < model.terms; ++m)
    views.push_back(
        {model.alpha.data() + m * n, model.beta.data() + m * n, model.decoder.data() + m * n});
  return views;
}

}  // namespace

double ustar_objective(const UstarModel& model, const std::vector<float>& fstar,
                       std::vector<double>* gradient, bool fit_decoder) {
  const int n = static_cast<int>(model.size());
  const int terms = model.terms;
  if (fstar.size() != std::size_t(n) * n) throw InternalError("F* size does not match U*");
  const UstarLayout layout = ustar_layout(model, fit_decoder);
  if (gradient) gradient->assign(layout.count(), 0.0);
  const auto views = term_views(model);
  double total = 0;
#pragma omp parallel reduction(+ : total)
  {
    // Column-indexed gradients (beta_m, v, g_m) accumulate across rows: one copy per thread.
    std::vector<double> column_gradient(gradient ? layout.count() : 0, 0.0);
    std::vector<double> residual(static_cast<std::size_t>(n));
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      const double ui = model.u[i];
      const float* row = fstar.data() + std::size_t(i) * n;
      // Pass 1: the residual row R_ip = U*_ip - F*_ip.
      for (int p = 0; p < n; ++p) residual[p] = ui * model.v[p] - double(row[p]);
      for (const auto& term : views) {
        const double a = term.alpha[i];
        for_each_run(model, i, [&](int p0, int k0, int length) {
          double* r = residual.data() + p0;
          const double *g = term.g + k0, *b = term.beta + p0;
          for (int t = 0; t < length; ++t) r[t] += a * g[t] * b[t];
        });
      }
      double row_total = 0;
      for (int p = 0; p < n; ++p) row_total += residual[p] * residual[p];
      total += row_total;
      if (!gradient) continue;
      // Pass 2: gradients, term by term, over contiguous runs.
      double grad_u = 0;
      double* grad_v = column_gradient.data() + layout.v();
      for (int p = 0; p < n; ++p) {
        grad_u += residual[p] * model.v[p];
        grad_v[p] += residual[p] * ui;
      }
      (*gradient)[layout.u() + std::size_t(i)] = 2 * grad_u;
      for (int m = 0; m < terms; ++m) {
        const auto& term = views[std::size_t(m)];
        const double a = term.alpha[i];
        double* grad_beta = column_gradient.data() + layout.beta(m);
        double* grad_g = fit_decoder ? column_gradient.data() + layout.decoder(m) : nullptr;
        double grad_alpha = 0;
        for_each_run(model, i, [&](int p0, int k0, int length) {
          const double *r = residual.data() + p0, *g = term.g + k0, *b = term.beta + p0;
          double* gb = grad_beta + p0;
          for (int t = 0; t < length; ++t) {
            grad_alpha += r[t] * g[t] * b[t];
            gb[t] += r[t] * a * g[t];
          }
          if (grad_g) {
            double* gg = grad_g + k0;
            for (int t = 0; t < length; ++t) gg[t] += r[t] * a * b[t];
          }
        });
        (*gradient)[layout.alpha(m) + std::size_t(i)] = 2 * grad_alpha;
      }
    }
    if (gradient) {
      // Everything but the row-indexed alpha and u blocks was accumulated per thread.
#pragma omp critical
      for (std::size_t index = 0; index < layout.count(); ++index)
        (*gradient)[index] += 2 * column_gradient[index];
    }
  }
  return total;
}

FlatFieldTerm make_flat_field_term(const std::vector<float>& f, const std::vector<float>& fstar,
                                   std::size_t n, double relative_weight) {
  FlatFieldTerm flat;
  flat.sensor.assign(n, 0.0);
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t j = 0; j < n; ++j) flat.sensor[p] += f[p * n + j];
  flat.target.assign(n, 0.0);
  double norm_fstar = 0, norm_target = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t p = 0; p < n; ++p) {
      flat.target[i] += double(fstar[i * n + p]) * flat.sensor[p];
      norm_fstar += double(fstar[i * n + p]) * fstar[i * n + p];
    }
    norm_target += flat.target[i] * flat.target[i];
  }
  flat.weight = relative_weight * norm_fstar / std::max(norm_target, 1e-300);
  return flat;
}

double flat_field_objective(const UstarModel& model, const FlatFieldTerm& term,
                            std::vector<double>* gradient, bool fit_decoder) {
  // Every product with G_m is a 2-D cyclic correlation or convolution with g_m, so the term and
  // its gradient cost a few FFTs of the r x s grid instead of a pass over all n^2 entries (at
  // the paper's size that pass cost as much as the Frobenius term itself). With the unnormalised
  // DFT ^ and real g, w: (G w)_i = sum_k g_k w_{i+k} = IDFT(conj(g^) w^)/n,
  // (G^T w)_p = sum_i w_i g_{p-i} = IDFT(g^ w^)/n, and sum_{p-i=k} a_i b_p = IDFT(conj(a^) b^)/n.
  using Complex = std::complex<double>;
  const int n = static_cast<int>(model.size());
  const int terms = model.terms;
  const UstarLayout layout = ustar_layout(model, fit_decoder);
  const fft::ComplexFft2d<double> transform(model.height, model.width);
  const auto& y = term.sensor;
  const double vy = std::inner_product(model.v.begin(), model.v.end(), y.begin(), 0.0);
  const auto spectrum_of = [&](const double* a, const double* b) {  // (a .* b)^, b may be null
    std::vector<Complex> spectrum(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) spectrum[i] = b ? a[i] * b[i] : a[i];
    transform.forward(spectrum.data(), spectrum.data());
    return spectrum;
  };
  // IDFT(x^ y^ or conj(x^) y^)/n, real part.
  const auto product = [&](const std::vector<Complex>& x, bool conjugate,
                           const std::vector<Complex>& z, double* out) {
    std::vector<Complex> work(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) work[i] = (conjugate ? std::conj(x[i]) : x[i]) * z[i];
    transform.inverse(work.data(), work.data());
    for (int i = 0; i < n; ++i) out[i] = work[i].real() / n;
  };
  // decoded_m = G_m (beta_m .* y); e = U* y - t.
  std::vector<std::vector<Complex>> decoder_spectra, sensor_spectra;
  std::vector<double> decoded(std::size_t(terms) * n), error(n);
  for (int i = 0; i < n; ++i) error[i] = model.u[i] * vy - term.target[i];
  for (int m = 0; m < terms; ++m) {
    const std::size_t offset = std::size_t(m) * n;
    decoder_spectra.push_back(spectrum_of(model.decoder.data() + offset, nullptr));
    sensor_spectra.push_back(spectrum_of(model.beta.data() + offset, y.data()));
    product(decoder_spectra.back(), true, sensor_spectra.back(), decoded.data() + offset);
    for (int i = 0; i < n; ++i) error[i] += model.alpha[offset + i] * decoded[offset + i];
  }
  double value = 0;
  for (double e : error) value += e * e;
  if (gradient) {
    if (gradient->size() != layout.count())
      throw InternalError("flat_field_objective: gradient has the wrong layout");
    auto& grad = *gradient;
    const double w2 = 2 * term.weight;
    const double ue = std::inner_product(model.u.begin(), model.u.end(), error.begin(), 0.0);
    std::vector<double> back(n);
    for (int m = 0; m < terms; ++m) {
      const std::size_t offset = std::size_t(m) * n;
      for (int i = 0; i < n; ++i)
        grad[layout.alpha(m) + std::size_t(i)] += w2 * error[i] * decoded[offset + i];
      // back = G_m^T (e .* alpha_m): the beta gradient; the decoder's sums e alpha against beta y.
      const auto weighted = spectrum_of(error.data(), model.alpha.data() + offset);
      product(decoder_spectra[m], false, weighted, back.data());
      for (int p = 0; p < n; ++p) grad[layout.beta(m) + std::size_t(p)] += w2 * y[p] * back[p];
      if (fit_decoder) {
        product(weighted, true, sensor_spectra[m], back.data());
        for (int k = 0; k < n; ++k) grad[layout.decoder(m) + std::size_t(k)] += w2 * back[k];
      }
    }
    for (int i = 0; i < n; ++i) grad[layout.u() + std::size_t(i)] += w2 * error[i] * vy;
    for (int p = 0; p < n; ++p) grad[layout.v() + std::size_t(p)] += w2 * y[p] * ue;
  }
  return term.weight * value;
}

namespace {

// R_ip = F*_ip - sum_{m < upto} alpha_m[i] g_m[k] beta_m[p]: what the first `upto` terms leave.
template <class Visit>
void for_each_residual(const UstarModel& model, const std::vector<float>& fstar, int upto, int i,
                       Visit&& visit) {
  const std::size_t n = model.size();
  const float* row = fstar.data() + std::size_t(i) * n;
  const auto views = term_views(model);
  for_each_entry(model, i, [&](int p, int k) {
    double residual = double(row[p]);
    for (int m = 0; m < upto; ++m) {
      const auto& view = views[std::size_t(m)];
      residual -= view.alpha[i] * view.g[k] * view.beta[p];
    }
    visit(p, k, residual);
  });
}

}  // namespace

UstarModel initial_ustar(const std::vector<float>& fstar, const ura::CodedAperture& aperture,
                         int alternations, bool fit_decoder, int terms) {
  UstarModel model;
  model.width = aperture.width;
  model.height = aperture.height;
  model.terms = terms;
  const int n = static_cast<int>(model.size());
  for (int m = 0; m < terms; ++m)
    model.decoder.insert(model.decoder.end(), aperture.decoder.begin(), aperture.decoder.end());
  model.alpha.assign(std::size_t(terms) * n, 0.0);
  model.beta.assign(std::size_t(terms) * n, 1.0);
  model.u.assign(n, 0.0);
  model.v.assign(n, 0.0);
  for (int m = 0; m < terms; ++m) {
    double* alpha = model.alpha.data() + std::size_t(m) * n;
    double* beta = model.beta.data() + std::size_t(m) * n;
    double* g = model.decoder.data() + std::size_t(m) * n;
    for (int round = 0; round < std::max(1, alternations); ++round) {
      // alpha_i = sum_p R_ip g_ip beta_p / sum_p (g_ip beta_p)^2, then the same for beta and g.
#pragma omp parallel for schedule(static)
      for (int i = 0; i < n; ++i) {
        double top = 0, bottom = 0;
        for_each_residual(model, fstar, m, i, [&](int p, int k, double residual) {
          top += residual * g[k] * beta[p];
          bottom += g[k] * g[k] * beta[p] * beta[p];
        });
        alpha[i] = bottom > 0 ? top / bottom : 0.0;
      }
      std::vector<double> numerator(n, 0.0), denominator(n, 0.0);
      for (int i = 0; i < n; ++i)
        for_each_residual(model, fstar, m, i, [&](int p, int k, double residual) {
          numerator[p] += residual * alpha[i] * g[k];
          denominator[p] += alpha[i] * alpha[i] * g[k] * g[k];
        });
      for (int p = 0; p < n; ++p)
        beta[p] = denominator[p] > 0 ? numerator[p] / denominator[p] : 0.0;
      if (!fit_decoder) continue;
      // g_k = sum_{p - i = k} R_ip alpha_i beta_p / sum_{p - i = k} (alpha_i beta_p)^2.
      std::fill(numerator.begin(), numerator.end(), 0.0);
      std::fill(denominator.begin(), denominator.end(), 0.0);
      for (int i = 0; i < n; ++i)
        for_each_residual(model, fstar, m, i, [&](int p, int k, double residual) {
          const double weight = alpha[i] * beta[p];
          numerator[k] += residual * weight;
          denominator[k] += weight * weight;
        });
      for (int k = 0; k < n; ++k) g[k] = denominator[k] > 0 ? numerator[k] / denominator[k] : 0.0;
    }
  }
  // Leading singular pair of R = F* - sum_m alpha_m G_m beta_m by power iteration.
  std::vector<double> u(n, 1.0 / std::sqrt(double(n))), v(n, 0.0);
  const auto residual_transpose_times_u = [&] {
    std::fill(v.begin(), v.end(), 0.0);
    for (int i = 0; i < n; ++i)
      for_each_residual(model, fstar, terms, i,
                        [&](int p, int, double residual) { v[p] += residual * u[i]; });
  };
  for (int iteration = 0; iteration < 20; ++iteration) {
    residual_transpose_times_u();
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      double sum = 0;
      for_each_residual(model, fstar, terms, i,
                        [&](int p, int, double residual) { sum += residual * v[p]; });
      u[i] = sum;
    }
    const double norm = std::sqrt(std::inner_product(u.begin(), u.end(), u.begin(), 0.0));
    if (norm == 0) break;
    for (auto& value : u) value /= norm;
  }
  residual_transpose_times_u();  // R ~ u (R^T u)^T with |u| = 1
  model.u = u;
  model.v = v;
  return model;
}

namespace {

// 1/sqrt(curvature) per parameter, each curvature floored at 1e-6 of its block's mean (alpha_m,
// beta_m, g_m, u, v), so that a parameter J barely sees does not get an enormous step.
Eigen::VectorXd jacobi_scaling(const std::vector<double>& curvature, const UstarLayout& layout) {
  Eigen::VectorXd scale(Eigen::Index(curvature.size()));
  const auto block = [&](std::size_t begin) {
    double mean = 0;
    for (std::size_t k = begin; k < begin + layout.n; ++k) mean += curvature[k];
    mean /= double(layout.n);
    const double floor = mean > 0 ? 1e-6 * mean : 1.0;
    for (std::size_t k = begin; k < begin + layout.n; ++k)
      scale[Eigen::Index(k)] = 1.0 / std::sqrt(std::max(curvature[k], floor));
  };
  for (int m = 0; m < layout.terms; ++m) {
    block(layout.alpha(m));
    block(layout.beta(m));
    if (layout.fit_decoder) block(layout.decoder(m));
  }
  block(layout.u());
  block(layout.v());
  return scale;
}

}  // namespace

UstarModel fit_ustar(const std::vector<float>& fstar, const ura::CodedAperture& aperture,
                     const UstarConfig& config, UstarFitReport& report,
                     const FlatFieldTerm* flat_field, const UstarSceneObjective* scenes) {
  const auto start = std::chrono::steady_clock::now();
  const bool fit_decoder = config.fit_decoder;
  UstarModel model =
      initial_ustar(fstar, aperture, config.initial_alternations, fit_decoder, config.terms);
  const UstarLayout layout = ustar_layout(model, fit_decoder);
  // L-BFGS runs on z = x / scale. With the training-scene objective, scale = 1/sqrt(Gauss-Newton
  // curvature) per parameter (Jacobi preconditioning, UstarSceneObjective::curvature); with the
  // Frobenius objective, 1.
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(Eigen::Index(layout.count()));
  if (scenes) scale = jacobi_scaling(scenes->curvature(model, fit_decoder), layout);
  Eigen::VectorXd scaled(scale.size());
  const auto unpack = [&](const Eigen::VectorXd& z) {
    scaled = scale.cwiseProduct(z);
    unpack_ustar(scaled.data(), layout, model);
  };
  const auto packed = pack_ustar(model, layout);
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(packed.data(), Eigen::Index(packed.size()))
                          .cwiseQuotient(scale);
  double norm_fstar = 0;
  for (float value : fstar) norm_fstar += double(value) * value;

  logging::ProgressReporter progress("L-BFGS", std::uint64_t(config.max_iterations), "evaluations");
  std::vector<double> gradient;
  auto objective = [&](const Eigen::VectorXd& point, Eigen::VectorXd& grad) {
    unpack(point);
    double value = 0;
    if (scenes) {
      gradient.assign(layout.count(), 0.0);
      value = scenes->evaluate(model, &gradient, fit_decoder);
    } else {
      value = ustar_objective(model, fstar, &gradient, fit_decoder);
      if (flat_field) value += flat_field_objective(model, *flat_field, &gradient, fit_decoder);
    }
    grad = Eigen::Map<const Eigen::VectorXd>(gradient.data(), Eigen::Index(gradient.size()))
               .cwiseProduct(scale);
    report.objective_history.push_back(value);
    ++report.evaluations;
    progress.advance();
    return value;
  };
  const auto total_objective = [&] {
    if (scenes) return scenes->evaluate(model, nullptr, fit_decoder);
    return ustar_objective(model, fstar, nullptr) +
           (flat_field ? flat_field_objective(model, *flat_field, nullptr) : 0.0);
  };
  report.initial_objective = total_objective();
  LBFGSpp::LBFGSParam<double> parameters;
  parameters.m = config.history;
  parameters.epsilon = 0;
  parameters.epsilon_rel = config.gradient_tolerance;
  parameters.past = 1;
  parameters.delta = 1e-14;
  parameters.max_iterations = config.max_iterations;
  parameters.max_linesearch = 40;
  parameters.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
  LBFGSpp::LBFGSSolver<double, LBFGSpp::LineSearchNocedalWright> solver(parameters);
  double value = 0;
  try {
    report.iterations = solver.minimize(objective, x, value);
  } catch (const std::exception& error) {
    // LBFGSpp throws when the line search cannot make progress, i.e. at the floor of float F*.
    report.stop_reason = error.what();
    report.iterations = -1;
  }
  unpack(x);
  progress.finish();
  report.objective = total_objective();
  report.relative_error = std::sqrt(ustar_objective(model, fstar, nullptr) / norm_fstar);
  if (flat_field && flat_field->weight > 0 && !scenes) {
    const double target = std::inner_product(flat_field->target.begin(), flat_field->target.end(),
                                             flat_field->target.begin(), 0.0);
    report.flat_field_error =
        std::sqrt(flat_field_objective(model, *flat_field, nullptr) / flat_field->weight / target);
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return model;
}

UstarOperator::UstarOperator(const UstarModel& model, int batch, fft::Planning planning)
    : batch_(batch), model_size_(model.size()), terms_(model.terms) {
  alpha_.assign(model.alpha.begin(), model.alpha.end());
  beta_.assign(model.beta.begin(), model.beta.end());
  u_.assign(model.u.begin(), model.u.end());
  v_.assign(model.v.begin(), model.v.end());
  const int pairs = (batch + 1) / 2;
  fft_ = std::make_unique<fft::ComplexFft2d<float>>(model.height, model.width, pairs, planning);
  const fft::ComplexFft2d<float> single(model.height, model.width, 1);
  const std::size_t n = model_size_;
  decoder_spectrum_.resize(std::size_t(terms_) * n);
  for (int m = 0; m < terms_; ++m) {
    std::vector<std::complex<float>> g(n);
    for (std::size_t k = 0; k < n; ++k) g[k] = float(model.decoder[m * n + k]);
    single.forward(g.data(), decoder_spectrum_.data() + m * n);
  }
  // Fold the 1/n of the unnormalised inverse FFT into the decoder spectra, conjugated: G y is
  // the cyclic correlation x[i] = sum_p g[p - i] y[p].
  const float scale = 1.0f / float(n);
  for (auto& value : decoder_spectrum_) value = std::conj(value) * scale;
  work_.resize(fft_->size());
}

void UstarOperator::apply(const float* sensor, float* scene, int count) const {
  if (count > batch_ || count < 0) throw InternalError("UstarOperator: batch too large");
  const std::size_t n = model_size_;
  for (int b = 0; b < count; ++b) {
    const float* y = sensor + b * n;
    double vy = 0;
    for (std::size_t p = 0; p < n; ++p) vy += double(v_[p]) * y[p];
    for (std::size_t i = 0; i < n; ++i) scene[b * n + i] = u_[i] * float(vy);
  }
  const int pairs = (count + 1) / 2;
  std::fill(work_.begin() + std::ptrdiff_t(std::size_t(pairs) * n), work_.end(), 0.0f);
  for (int m = 0; m < terms_; ++m) {
    const float* beta = beta_.data() + m * n;
    const float* alpha = alpha_.data() + m * n;
    const std::complex<float>* decoder = decoder_spectrum_.data() + m * n;
    for (int pair = 0; pair < pairs; ++pair) {
      std::complex<float>* z = work_.data() + std::size_t(pair) * n;
      const float* first = sensor + std::size_t(2 * pair) * n;
      if (2 * pair + 1 < count) {
        const float* second = first + n;
        for (std::size_t p = 0; p < n; ++p) z[p] = {beta[p] * first[p], beta[p] * second[p]};
      } else {
        for (std::size_t p = 0; p < n; ++p) z[p] = {beta[p] * first[p], 0.0f};
      }
    }
    fft_->forward(work_.data(), work_.data());
    for (int pair = 0; pair < pairs; ++pair) {
      std::complex<float>* z = work_.data() + std::size_t(pair) * n;
      for (std::size_t k = 0; k < n; ++k) z[k] *= decoder[k];
    }
    fft_->inverse(work_.data(), work_.data());
    for (int pair = 0; pair < pairs; ++pair) {
      const std::complex<float>* z = work_.data() + std::size_t(pair) * n;
      float* first = scene + std::size_t(2 * pair) * n;
      for (std::size_t i = 0; i < n; ++i) first[i] += alpha[i] * z[i].real();
      if (2 * pair + 1 < count) {
        float* second = first + n;
        for (std::size_t i = 0; i < n; ++i) second[i] += alpha[i] * z[i].imag();
      }
    }
  }
}

}  // namespace lwir::recon
