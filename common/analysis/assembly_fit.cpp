#include "common/analysis/assembly_fit.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unsupported/Eigen/LevenbergMarquardt>

#include "common/core/errors.h"

namespace lwir::analysis {

namespace {

// The projected residual of every frame for one assembly, with the model's call counted.
class ProjectedResidual {
 public:
  ProjectedResidual(const std::vector<std::vector<double>>& frames, const AssemblyModel& model,
                    double blur, int width, int height, const FitProgress& progress, int& count)
      : model_(model),
        blur_(blur),
        width_(width),
        height_(height),
        progress_(progress),
        count_(count) {
    for (const auto& frame : frames)
      frames_.push_back(blur > 0 ? gaussian_blur(frame, width, height, blur) : frame);
    for (const auto& frame : frames_) values_ += frame.size();
  }
  std::size_t values() const { return values_; }

  // r = y - a F - b for every frame, concatenated; the per-frame fits into `fits`.
  Eigen::VectorXd operator()(const Assembly& assembly, std::vector<FrameResidual>* fits = nullptr) {
    const std::string key =
        fmt::format("{:a} {:a} {:a} {:a}", assembly[0], assembly[1], assembly[2], assembly[3]);
    auto cached = memo_.find(key);
    if (cached == memo_.end()) {
      auto columns = model_(assembly);
      ++count_;
      if (columns.size() != frames_.size())
        throw InternalError("assembly model: one column per frame expected");
      Entry entry;
      entry.residual.resize(Eigen::Index(values_));
      Eigen::Index at = 0;
      for (std::size_t k = 0; k < frames_.size(); ++k) {
        auto column = blur_ > 0 ? gaussian_blur(columns[k], width_, height_, blur_) : columns[k];
        if (column.size() != frames_[k].size())
          throw InternalError("assembly model: a column of another size than its frame");
        const auto fit = project_frame(frames_[k], column);
        for (std::size_t i = 0; i < column.size(); ++i)
          entry.residual[at++] = frames_[k][i] - fit.gain * column[i] - fit.background;
        entry.fits.push_back(fit);
      }
      cached = memo_.emplace(key, std::move(entry)).first;
      if (progress_)
        progress_(count_, assembly, cached->second.residual.norm() / std::sqrt(double(values_)));
    }
    if (fits) *fits = cached->second.fits;
    return cached->second.residual;
  }

 private:
  struct Entry {
    Eigen::VectorXd residual;
    std::vector<FrameResidual> fits;
  };
  const AssemblyModel& model_;
  double blur_;
  int width_, height_;
  const FitProgress& progress_;
  int& count_;
  std::vector<std::vector<double>> frames_;
  std::size_t values_ = 0;
  std::map<std::string, Entry> memo_;  // the LM asks for f(x) again at its Jacobian points
};

// x (the fitted parameters over their scales) <-> the assembly.
struct Scaling {
  Assembly base;
  std::vector<int> parameters;
  Assembly steps;
  Assembly at(const Eigen::VectorXd& x) const {
    Assembly assembly = base;
    for (std::size_t j = 0; j < parameters.size(); ++j)
      assembly[parameters[j]] = x[Eigen::Index(j)] * steps[parameters[j]];
    return assembly;
  }
  Eigen::VectorXd of(const Assembly& assembly) const {
    Eigen::VectorXd x(Eigen::Index(parameters.size()));
    for (std::size_t j = 0; j < parameters.size(); ++j)
      x[Eigen::Index(j)] = assembly[parameters[j]] / steps[parameters[j]];
    return x;
  }
};

struct LmFunctor : Eigen::DenseFunctor<double> {
  LmFunctor(ProjectedResidual& residual, const Scaling& scaling)
      : Eigen::DenseFunctor<double>(int(scaling.parameters.size()), int(residual.values())),
        residual_(residual),
        scaling_(scaling) {}
  int operator()(const InputType& x, ValueType& fvec) const {
    fvec = residual_(scaling_.at(x));
    return 0;
  }
  // Forward differences of one step (x is in steps) per parameter.
  int df(const InputType& x, JacobianType& fjac) const {
    const Eigen::VectorXd f0 = residual_(scaling_.at(x));
    fjac.resize(f0.size(), x.size());
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      InputType moved = x;
      moved[j] += 1.0;
      fjac.col(j) = residual_(scaling_.at(moved)) - f0;
    }
    return 0;
  }
  ProjectedResidual& residual_;
  const Scaling& scaling_;
};

const char* status_text(Eigen::LevenbergMarquardtSpace::Status status) {
  using namespace Eigen::LevenbergMarquardtSpace;
  switch (status) {
    case RelativeReductionTooSmall:
      return "the residual stopped decreasing";
    case RelativeErrorTooSmall:
      return "the step became negligible";
    case RelativeErrorAndReductionTooSmall:
      return "the step and the residual change negligible";
    case CosinusTooSmall:
      return "the residual is orthogonal to the Jacobian";
    case FtolTooSmall:
    case XtolTooSmall:
    case GtolTooSmall:
      return "no further improvement is possible at machine precision";
    case TooManyFunctionEvaluation:
      return "the iteration limit was reached";
    default:
      return "the fit could not start";
  }
}

bool converged(Eigen::LevenbergMarquardtSpace::Status status) {
  using namespace Eigen::LevenbergMarquardtSpace;
  return status != TooManyFunctionEvaluation && status != ImproperInputParameters &&
         status != NotStarted && status != Running && status != UserAsked;
}

}  // namespace

FrameResidual project_frame(const std::vector<double>& frame, const std::vector<double>& column) {
  const double n = double(frame.size());
  double mean_y = 0, mean_c = 0;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    mean_y += frame[i];
    mean_c += column[i];
  }
  mean_y /= n;
  mean_c /= n;
  double cc = 0, cy = 0, yy = 0;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const double dc = column[i] - mean_c, dy = frame[i] - mean_y;
    cc += dc * dc;
    cy += dc * dy;
    yy += dy * dy;
  }
  FrameResidual fit;
  fit.gain = cc > 0 ? cy / cc : 0;
  fit.background = mean_y - fit.gain * mean_c;
  fit.correlation = cc > 0 && yy > 0 ? cy / std::sqrt(cc * yy) : 0;
  fit.rms = std::sqrt(std::max(0.0, yy - fit.gain * cy) / n);
  return fit;
}

std::vector<double> gaussian_blur(const std::vector<double>& image, int width, int height,
                                  double sigma) {
  const int radius = int(std::ceil(3 * sigma));
  std::vector<double> kernel(std::size_t(2 * radius + 1));
  for (int d = -radius; d <= radius; ++d)
    kernel[std::size_t(d + radius)] = std::exp(-0.5 * d * d / (sigma * sigma));
  const auto pass = [&](const std::vector<double>& in, bool along_x) {
    std::vector<double> out(in.size(), 0.0);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        double sum = 0, weight = 0;
        for (int d = -radius; d <= radius; ++d) {
          const int sx = along_x ? x + d : x, sy = along_x ? y : y + d;
          if (sx < 0 || sy < 0 || sx >= width || sy >= height) continue;
          const double w = kernel[std::size_t(d + radius)];
          sum += w * in[std::size_t(sy) * width + sx];
          weight += w;
        }
        out[std::size_t(y) * width + x] = sum / weight;
      }
    return out;
  };
  return pass(pass(image, true), false);
}

namespace {

// The summed normalised correlation of frames[k](x) with columns[k](x - s) over their overlap,
// for every shift s within +-max_shift: [(sy + max_shift) * side + sx + max_shift].
std::vector<double> correlation_scores(const std::vector<std::vector<double>>& frames,
                                       const std::vector<std::vector<double>>& columns, int width,
                                       int height, int max_shift) {
  const int side = 2 * max_shift + 1;
  std::vector<double> score(std::size_t(side) * side, 0.0);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& y = frames[k];
    const auto& c = columns[k];
    for (int sy = -max_shift; sy <= max_shift; ++sy)
      for (int sx = -max_shift; sx <= max_shift; ++sx) {
        // Normalised correlation over the overlap of y(x) and c(x - s).
        double n = 0, my = 0, mc = 0;
        for (int py = std::max(0, sy); py < std::min(height, height + sy); ++py)
          for (int px = std::max(0, sx); px < std::min(width, width + sx); ++px) {
            my += y[std::size_t(py) * width + px];
            mc += c[std::size_t(py - sy) * width + px - sx];
            ++n;
          }
        if (n < 4) continue;
        my /= n;
        mc /= n;
        double yc = 0, yy = 0, cc = 0;
        for (int py = std::max(0, sy); py < std::min(height, height + sy); ++py)
          for (int px = std::max(0, sx); px < std::min(width, width + sx); ++px) {
            const double a = y[std::size_t(py) * width + px] - my;
            const double b = c[std::size_t(py - sy) * width + px - sx] - mc;
            yc += a * b;
            yy += a * a;
            cc += b * b;
          }
        if (yy > 0 && cc > 0)
          score[std::size_t(sy + max_shift) * side + sx + max_shift] += yc / std::sqrt(yy * cc);
      }
  }
  return score;
}

}  // namespace

double peak_correlation(const std::vector<double>& frame, const std::vector<double>& column,
                        int width, int height, int max_shift) {
  const auto score = correlation_scores({frame}, {column}, width, height, max_shift);
  return *std::max_element(score.begin(), score.end());
}

std::array<double, 2> correlation_shift(const std::vector<std::vector<double>>& frames,
                                        const std::vector<std::vector<double>>& columns, int width,
                                        int height, int max_shift) {
  const int side = 2 * max_shift + 1;
  const auto score = correlation_scores(frames, columns, width, height, max_shift);
  std::size_t best = 0;
  for (std::size_t i = 1; i < score.size(); ++i)
    if (score[i] > score[best]) best = i;
  const int bx = int(best % side), by = int(best / side);
  // A parabola through the peak and its neighbours, per axis.
  const auto refine = [&](std::size_t stride, int index) {
    if (index == 0 || index == side - 1) return 0.0;
    const double l = score[best - stride], c = score[best], r = score[best + stride];
    const double curvature = l - 2 * c + r;
    return curvature < 0 ? 0.5 * (l - r) / curvature : 0.0;
  };
  return {bx - max_shift + refine(1, bx), by - max_shift + refine(std::size_t(side), by)};
}

AssemblyFit fit_assembly(const std::vector<PointSourceFrame>& frames, const AssemblyModel& model,
                         const Assembly& start, const AssemblyFitConfig& config,
                         const FitProgress& progress) {
  if (frames.empty()) throw InternalError("fit_assembly: no frames");
  if (config.parameters.empty()) throw InternalError("fit_assembly: no parameters");
  AssemblyFit fit;
  std::vector<std::vector<double>> images;
  for (const auto& frame : frames) images.push_back(frame.cells);
  const auto fitted = [&](int k) {
    for (int p : config.parameters)
      if (p == k) return true;
    return false;
  };

  // The lateral start: where the frames correlate best with the start geometry's columns.
  fit.start = start;
  if (config.max_shift_cells > 0 && (fitted(0) || fitted(1))) {
    const auto columns = model(start);
    ++fit.evaluations;
    if (progress) progress(fit.evaluations, start, 0);
    const auto shift =
        correlation_shift(images, columns, config.width, config.height, config.max_shift_cells);
    fit.correlation_shift_cells = {int(std::lround(shift[0])), int(std::lround(shift[1]))};
    if (fitted(0)) fit.start.offset_x_um += shift[0] * config.cell_pitch_um;
    if (fitted(1)) fit.start.offset_y_um += shift[1] * config.cell_pitch_um;
  }

  Scaling scaling{fit.start, config.parameters, config.steps};
  Eigen::VectorXd x = scaling.of(fit.start);
  Eigen::LevenbergMarquardtSpace::Status status{};
  // Pass 1 on blurred images (a wider basin), pass 2 on the images themselves.
  for (const double blur : {config.blur_cells, 0.0}) {
    if (blur == config.blur_cells && blur <= 0) continue;
    ProjectedResidual residual(images, model, blur, config.width, config.height, progress,
                               fit.evaluations);
    LmFunctor functor(residual, scaling);
    Eigen::LevenbergMarquardt<LmFunctor> lm(functor);
    lm.setXtol(config.tolerance);
    lm.setFtol(config.tolerance);
    // Each iteration costs one Jacobian (one evaluation per parameter) and a few trial steps.
    lm.setMaxfev(config.max_iterations);
    status = lm.minimize(x);
    fit.iterations += int(lm.iterations());
  }
  fit.converged = converged(status);
  fit.stop_reason = status_text(status);
  fit.fitted = scaling.at(x);

  // Residuals and uncertainties at the fit, on the unblurred images.
  ProjectedResidual residual(images, model, 0, config.width, config.height, progress,
                             fit.evaluations);
  const Eigen::VectorXd r = residual(fit.fitted, &fit.frames);
  LmFunctor functor(residual, scaling);
  Eigen::MatrixXd jacobian;
  functor.df(x, jacobian);
  const double m = double(r.size());
  const double dof = m - double(x.size()) - 2.0 * double(frames.size());
  fit.rms = r.norm() / std::sqrt(m);
  fit.residual_sigma = r.norm() / std::sqrt(std::max(dof, 1.0));
  const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
  const Eigen::MatrixXd covariance = fit.residual_sigma * fit.residual_sigma *
                                     normal.completeOrthogonalDecomposition().pseudoInverse();
  const std::size_t n = config.parameters.size();
  fit.correlation_matrix.assign(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const int p = config.parameters[i];
    fit.sigma[p] =
        std::sqrt(std::max(0.0, covariance(Eigen::Index(i), Eigen::Index(i)))) * config.steps[p];
    for (std::size_t j = 0; j < n; ++j) {
      const double d = std::sqrt(covariance(Eigen::Index(i), Eigen::Index(i)) *
                                 covariance(Eigen::Index(j), Eigen::Index(j)));
      fit.correlation_matrix[i * n + j] =
          d > 0 ? covariance(Eigen::Index(i), Eigen::Index(j)) / d : 0;
    }
  }
  return fit;
}

}  // namespace lwir::analysis
