#pragma once
// The camera as assembled, fitted to captured point-source frames (calibrate, issue 27;
// docs/calibration.md). Frame k, NUC-corrected and binned, is modelled as
//   y_k = a_k F_theta_k(p) + b_k,
// F_theta(p) the simulated column of the source direction theta for the camera perturbed by
// p = (dX, dY, dZ, roll), a_k (the source's strength) and b_k (the background) per frame. a and b
// are solved in closed form for every p (variable projection), and p by Levenberg-Marquardt
// (Eigen's unsupported module, a port of MINPACK's lmder) with forward-difference Jacobians of
// the projected residual. Before it: a lateral start from the cross-correlation peak of the frames
// against the start geometry's columns (a mask shift moves the pattern on the sensor by as much),
// and a first pass on blurred images, whose basin is wider. The 1-sigma uncertainties are
// sqrt(diag(s^2 (J^T J)^-1)) at the fit, s^2 the residual variance per degree of freedom.
// The model is a function, so that the fit is tested on closed forms as well as the simulator.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "common/optics/assembly.h"

namespace lwir::analysis {

// The assembly (optics/assembly.h), fitted here in the units of the simulation section's keys.
using optics::Assembly;
using optics::assembly_parameter_index;
using optics::assembly_parameter_name;
using optics::assembly_simulation_key;

// One captured direction: its cells [height][width] (NUC-corrected, binned) and tangents.
struct PointSourceFrame {
  std::string name;
  double tangent_x = 0, tangent_y = 0;
  std::vector<double> cells;
};

// The simulated columns of the frames' directions for an assembly, [frame][cell].
using AssemblyModel = std::function<std::vector<std::vector<double>>(const Assembly&)>;

struct AssemblyFitConfig {
  std::vector<int> parameters = {0, 1, 2, 3};  // fitted; the others stay at the start
  // Forward-difference steps, which are also each parameter's scale in the fit.
  Assembly steps{1.0, 1.0, 4.0, 0.02};
  int max_iterations = 40;    // Levenberg-Marquardt iterations per pass
  double tolerance = 1e-6;    // relative change of the step and of the residual
  double blur_cells = 1.0;    // sigma of the first pass's Gaussian blur (0: no such pass)
  int max_shift_cells = 4;    // the cross-correlation search, +-cells (0: none)
  double cell_pitch_um = 51;  // converts the correlation shift to a mask offset
  int width = 0, height = 0;  // the cells' image
};

struct FrameResidual {
  double gain = 0, background = 0;  // a_k, b_k
  double rms = 0;                   // of y_k - a_k F - b_k, in the frames' units
  double correlation = 0;           // of y_k with F_theta_k(p)
};

struct AssemblyFit {
  Assembly start;  // after the correlation search
  Assembly fitted;
  Assembly sigma;                          // 1 sigma; 0 for the parameters not fitted
  std::vector<double> correlation_matrix;  // [fitted][fitted]
  std::vector<FrameResidual> frames;
  double rms = 0;             // over all frames' cells
  double residual_sigma = 0;  // s: the rms per degree of freedom
  int evaluations = 0;        // model calls
  int iterations = 0;         // Levenberg-Marquardt iterations, both passes
  bool converged = false;
  std::string stop_reason;
  std::array<int, 2> correlation_shift_cells{0, 0};  // of the search (0, 0 when none)
};

// Called after every model evaluation: how many so far, the assembly, the rms residual.
using FitProgress = std::function<void(int evaluations, const Assembly&, double rms)>;

AssemblyFit fit_assembly(const std::vector<PointSourceFrame>& frames, const AssemblyModel& model,
                         const Assembly& start, const AssemblyFitConfig& config,
                         const FitProgress& progress = {});

// y ~ a c + b by least squares; the residual's rms and the correlation of y with c.
FrameResidual project_frame(const std::vector<double>& frame, const std::vector<double>& column);

// A separable Gaussian blur of [height][width] (sigma in cells), normalised at the edges.
std::vector<double> gaussian_blur(const std::vector<double>& image, int width, int height,
                                  double sigma);

// The largest normalised correlation of `frame` with `column`(x - shift) over their overlap,
// for shifts within +-max_shift (the scorer of correlation_shift).
double peak_correlation(const std::vector<double>& frame, const std::vector<double>& column,
                        int width, int height, int max_shift);

// The shift (in cells, sub-cell by a parabola through the peak) maximising the summed normalised
// cross-correlation of frames[k] against columns[k](x - shift) within +-max_shift.
std::array<double, 2> correlation_shift(const std::vector<std::vector<double>>& frames,
                                        const std::vector<std::vector<double>>& columns, int width,
                                        int height, int max_shift);

}  // namespace lwir::analysis
