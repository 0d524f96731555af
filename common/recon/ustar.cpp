#include "common/recon/ustar.h"

#include <LBFGS.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "common/cli/progress.h"

namespace lwir::recon {

UstarConfig parse_ustar_config(config::ConfigNode& node) {
  UstarConfig config;
  config.flat_field_weight = node.get_number("flat_field_weight", 0.0, 1e6, 1.0);
  config.max_iterations = static_cast<int>(node.get_int("max_iterations", 1, 100000, 500));
  config.gradient_tolerance = node.get_number("gradient_tolerance", 1e-16, 1.0, 1e-10);
  config.history = static_cast<int>(node.get_int("history", 1, 100, 10));
  config.initial_alternations = static_cast<int>(node.get_int("initial_alternations", 0, 100, 3));
  node.finish();
  return config;
}

namespace {

// Visits every (i, p) with the decoder value G_ip = g[(py - iy) mod s][(px - ix) mod r], row by
// row (rows in parallel): visit(i, p, g_ip) inside, then row_done(i).
template <class Visit>
void for_each_entry(const UstarModel& model, int i, Visit&& visit) {
  const int w = model.width, h = model.height;
  const int ix = i % w, iy = i / w;
  for (int py = 0; py < h; ++py) {
    const double* g_row = model.decoder.data() + std::size_t((py - iy + h) % h) * w;
    const int base = py * w;
    for (int px = 0; px < w; ++px) {
      const int gx = px - ix < 0 ? px - ix + w : px - ix;
      visit(base + px, g_row[gx]);
    }
  }
}

}  // namespace

double ustar_objective(const UstarModel& model, const std::vector<float>& fstar,
                       std::vector<double>* gradient) {
  const int n = static_cast<int>(model.size());
  if (fstar.size() != std::size_t(n) * n) throw std::invalid_argument("F* size does not match U*");
  if (gradient) gradient->assign(4 * std::size_t(n), 0.0);
  double total = 0;
#pragma omp parallel reduction(+ : total)
  {
    // Column-indexed gradients (beta, v) accumulate across rows: one copy per thread.
    std::vector<double> grad_beta(gradient ? n : 0, 0.0), grad_v(gradient ? n : 0, 0.0);
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      const double a = model.alpha[i], ui = model.u[i];
      const float* row = fstar.data() + std::size_t(i) * n;
      double grad_alpha = 0, grad_u = 0, row_total = 0;
      for_each_entry(model, i, [&](int p, double g) {
        const double residual = a * g * model.beta[p] + ui * model.v[p] - double(row[p]);
        row_total += residual * residual;
        if (gradient) {
          grad_alpha += residual * g * model.beta[p];
          grad_u += residual * model.v[p];
          grad_beta[p] += residual * a * g;
          grad_v[p] += residual * ui;
        }
      });
      total += row_total;
      if (gradient) {
        (*gradient)[i] = 2 * grad_alpha;
        (*gradient)[2 * std::size_t(n) + i] = 2 * grad_u;
      }
    }
    if (gradient) {
#pragma omp critical
      for (int p = 0; p < n; ++p) {
        (*gradient)[std::size_t(n) + p] += 2 * grad_beta[p];
        (*gradient)[3 * std::size_t(n) + p] += 2 * grad_v[p];
      }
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
                            std::vector<double>* gradient) {
  const int n = static_cast<int>(model.size());
  const auto& y = term.sensor;
  const double vy = std::inner_product(model.v.begin(), model.v.end(), y.begin(), 0.0);
  std::vector<double> decoded(n), error(n);  // s_i = sum_p G_ip beta_p y_p; e = U* y - t
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    for_each_entry(model, i, [&](int p, double g) { sum += g * model.beta[p] * y[p]; });
    decoded[i] = sum;
    error[i] = model.alpha[i] * sum + model.u[i] * vy - term.target[i];
  }
  double value = 0;
  for (double e : error) value += e * e;
  if (gradient) {
    const double w2 = 2 * term.weight;
    const double ue = std::inner_product(model.u.begin(), model.u.end(), error.begin(), 0.0);
    std::vector<double> back(n, 0.0);  // sum_i e_i alpha_i G_ip
    for (int i = 0; i < n; ++i) {
      (*gradient)[i] += w2 * error[i] * decoded[i];
      (*gradient)[2 * std::size_t(n) + i] += w2 * error[i] * vy;
      const double weight = error[i] * model.alpha[i];
      for_each_entry(model, i, [&](int p, double g) { back[p] += weight * g; });
    }
    for (int p = 0; p < n; ++p) {
      (*gradient)[std::size_t(n) + p] += w2 * y[p] * back[p];
      (*gradient)[3 * std::size_t(n) + p] += w2 * y[p] * ue;
    }
  }
  return term.weight * value;
}

UstarModel initial_ustar(const std::vector<float>& fstar, const ura::CodedAperture& aperture,
                         int alternations) {
  UstarModel model;
  model.width = aperture.width;
  model.height = aperture.height;
  model.decoder = aperture.decoder;
  const int n = static_cast<int>(model.size());
  model.alpha.assign(n, 1.0);
  model.beta.assign(n, 1.0);
  model.u.assign(n, 0.0);
  model.v.assign(n, 0.0);
  for (int round = 0; round < std::max(1, alternations); ++round) {
    // alpha_i = sum_p F*_ip g_ip beta_p / sum_p (g_ip beta_p)^2, then the same for beta.
    std::vector<double> numerator(n, 0.0), denominator(n, 0.0);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      const float* row = fstar.data() + std::size_t(i) * n;
      double top = 0, bottom = 0;
      for_each_entry(model, i, [&](int p, double g) {
        top += double(row[p]) * g * model.beta[p];
        bottom += g * g * model.beta[p] * model.beta[p];
      });
      model.alpha[i] = bottom > 0 ? top / bottom : 0.0;
    }
    for (int i = 0; i < n; ++i) {
      const float* row = fstar.data() + std::size_t(i) * n;
      for_each_entry(model, i, [&](int p, double g) {
        numerator[p] += double(row[p]) * model.alpha[i] * g;
        denominator[p] += model.alpha[i] * model.alpha[i] * g * g;
      });
    }
    for (int p = 0; p < n; ++p)
      model.beta[p] = denominator[p] > 0 ? numerator[p] / denominator[p] : 0.0;
  }
  // Leading singular pair of R = F* - alpha G beta by power iteration: u <- R v, v <- R^T u.
  std::vector<double> u(n, 1.0 / std::sqrt(double(n))), v(n, 0.0);
  for (int iteration = 0; iteration < 20; ++iteration) {
    std::fill(v.begin(), v.end(), 0.0);
    for (int i = 0; i < n; ++i) {
      const float* row = fstar.data() + std::size_t(i) * n;
      for_each_entry(model, i, [&](int p, double g) {
        v[p] += (double(row[p]) - model.alpha[i] * g * model.beta[p]) * u[i];
      });
    }
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      const float* row = fstar.data() + std::size_t(i) * n;
      double sum = 0;
      for_each_entry(model, i, [&](int p, double g) {
        sum += (double(row[p]) - model.alpha[i] * g * model.beta[p]) * v[p];
      });
      u[i] = sum;
    }
    const double norm = std::sqrt(std::inner_product(u.begin(), u.end(), u.begin(), 0.0));
    if (norm == 0) break;
    for (auto& value : u) value /= norm;
  }
  // R ~ u (R^T u)^T with |u| = 1.
  std::fill(v.begin(), v.end(), 0.0);
  for (int i = 0; i < n; ++i) {
    const float* row = fstar.data() + std::size_t(i) * n;
    for_each_entry(model, i, [&](int p, double g) {
      v[p] += (double(row[p]) - model.alpha[i] * g * model.beta[p]) * u[i];
    });
  }
  model.u = u;
  model.v = v;
  return model;
}

UstarModel fit_ustar(const std::vector<float>& fstar, const ura::CodedAperture& aperture,
                     const UstarConfig& config, UstarFitReport& report,
                     const FlatFieldTerm* flat_field) {
  const auto start = std::chrono::steady_clock::now();
  UstarModel model = initial_ustar(fstar, aperture, config.initial_alternations);
  const int n = static_cast<int>(model.size());
  const auto unpack = [&](const Eigen::VectorXd& x) {
    for (int i = 0; i < n; ++i) {
      model.alpha[i] = x[i];
      model.beta[i] = x[n + i];
      model.u[i] = x[2 * n + i];
      model.v[i] = x[3 * n + i];
    }
  };
  Eigen::VectorXd x(4 * n);
  for (int i = 0; i < n; ++i) {
    x[i] = model.alpha[i];
    x[n + i] = model.beta[i];
    x[2 * n + i] = model.u[i];
    x[3 * n + i] = model.v[i];
  }
  double norm_fstar = 0;
  for (float value : fstar) norm_fstar += double(value) * value;

  cli::ProgressReporter progress("L-BFGS", std::uint64_t(config.max_iterations), "evaluations");
  std::vector<double> gradient;
  auto objective = [&](const Eigen::VectorXd& point, Eigen::VectorXd& grad) {
    unpack(point);
    double value = ustar_objective(model, fstar, &gradient);
    if (flat_field) value += flat_field_objective(model, *flat_field, &gradient);
    grad = Eigen::Map<const Eigen::VectorXd>(gradient.data(), 4 * n);
    report.objective_history.push_back(value);
    ++report.evaluations;
    progress.advance();
    return value;
  };
  const auto total_objective = [&] {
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
  if (flat_field && flat_field->weight > 0) {
    const double target = std::inner_product(flat_field->target.begin(), flat_field->target.end(),
                                             flat_field->target.begin(), 0.0);
    report.flat_field_error =
        std::sqrt(flat_field_objective(model, *flat_field, nullptr) / flat_field->weight / target);
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return model;
}

UstarOperator::UstarOperator(const UstarModel& model, int batch)
    : batch_(batch), model_size_(model.size()) {
  alpha_.assign(model.alpha.begin(), model.alpha.end());
  beta_.assign(model.beta.begin(), model.beta.end());
  u_.assign(model.u.begin(), model.u.end());
  v_.assign(model.v.begin(), model.v.end());
  fft_ = std::make_unique<fft::RealFft2d<float>>(model.height, model.width, batch);
  fft::RealFft2d<float> single(model.height, model.width, 1);
  const std::vector<float> g(model.decoder.begin(), model.decoder.end());
  decoder_spectrum_.resize(single.spectrum_size());
  single.forward(g.data(), decoder_spectrum_.data());
  // Fold the 1/n of the unnormalised inverse FFT into the decoder spectrum, conjugated: G y is
  // the cyclic correlation x[i] = sum_p g[p - i] y[p].
  const float scale = 1.0f / float(model_size_);
  for (auto& value : decoder_spectrum_) value = std::conj(value) * scale;
  work_.resize(fft_->real_size());
  spectrum_.resize(fft_->spectrum_size());
}

void UstarOperator::apply(const float* sensor, float* scene, int count) const {
  if (count > batch_ || count < 0) throw std::invalid_argument("UstarOperator: batch too large");
  const std::size_t n = model_size_;
  std::fill(work_.begin() + std::ptrdiff_t(count * n), work_.end(), 0.0f);
  for (int b = 0; b < count; ++b)
    for (std::size_t p = 0; p < n; ++p) work_[b * n + p] = beta_[p] * sensor[b * n + p];
  fft_->forward(work_.data(), spectrum_.data());
  const std::size_t per_frame = decoder_spectrum_.size();
  for (int b = 0; b < count; ++b)
    for (std::size_t k = 0; k < per_frame; ++k)
      spectrum_[b * per_frame + k] *= decoder_spectrum_[k];
  fft_->inverse(spectrum_.data(), work_.data());
  for (int b = 0; b < count; ++b) {
    const float* y = sensor + b * n;
    double vy = 0;
    for (std::size_t p = 0; p < n; ++p) vy += double(v_[p]) * y[p];
    for (std::size_t i = 0; i < n; ++i)
      scene[b * n + i] = alpha_[i] * work_[b * n + i] + u_[i] * float(vy);
  }
}

}  // namespace lwir::recon
