// Long on purpose (about 460 lines): the FFTW wrapper (plans of every shape and precision,
// aligned storage, threads, the wisdom calls), the one file that includes fftw3.h.
#include "common/fft/fft.h"

#include <fftw3.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <stdexcept>
#include <thread>

#include "common/core/errors.h"

namespace lwir::fft {
namespace {

// FFTW's planner is not thread-safe; executing plans is.
std::mutex& planner_mutex() {
  static std::mutex mutex;
  return mutex;
}

int g_threads = 0;

int effective_threads() {
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return g_threads > 0 ? g_threads : hardware;
}

void ensure_threads_initialised() {
  static const bool initialised = [] {
    return fftw_init_threads() != 0 && fftwf_init_threads() != 0;
  }();
  if (!initialised) throw RuntimeError("FFTW threads could not be initialised");
}

unsigned planner_flags(Planning planning) {
  return planning == Planning::measure ? FFTW_MEASURE : FFTW_ESTIMATE;
}

// Maps the FFTW API of each precision onto one set of names.
template <class Real>
struct Api;

template <>
struct Api<double> {
  using Plan = fftw_plan;
  using FftwComplex = fftw_complex;
  static void* malloc(std::size_t bytes) { return fftw_malloc(bytes); }
  static void free(void* pointer) { fftw_free(pointer); }
  static void plan_with_threads(int n) { fftw_plan_with_nthreads(n); }
  static int alignment_of(const double* pointer) {
    return fftw_alignment_of(const_cast<double*>(pointer));
  }
  static Plan many_r2c(int rank, const int* n, int howmany, double* in, FftwComplex* out,
                       unsigned flags) {
    return fftw_plan_many_dft_r2c(rank, n, howmany, in, nullptr, 1, n[0] * n[1], out, nullptr, 1,
                                  n[0] * (n[1] / 2 + 1), flags);
  }
  static Plan many_c2r(int rank, const int* n, int howmany, FftwComplex* in, double* out,
                       unsigned flags) {
    return fftw_plan_many_dft_c2r(rank, n, howmany, in, nullptr, 1, n[0] * (n[1] / 2 + 1), out,
                                  nullptr, 1, n[0] * n[1], flags);
  }
  static Plan many_c2c(int rank, const int* n, int howmany, FftwComplex* in, FftwComplex* out,
                       int sign, unsigned flags) {
    return fftw_plan_many_dft(rank, n, howmany, in, nullptr, 1, n[0] * n[1], out, nullptr, 1,
                              n[0] * n[1], sign, flags);
  }
  static void execute_r2c(Plan plan, double* in, FftwComplex* out) {
    fftw_execute_dft_r2c(plan, in, out);
  }
  static void execute_c2r(Plan plan, FftwComplex* in, double* out) {
    fftw_execute_dft_c2r(plan, in, out);
  }
  static void execute_c2c(Plan plan, FftwComplex* in, FftwComplex* out) {
    fftw_execute_dft(plan, in, out);
  }
  static Plan lines_c2c(int length, int count, int stride, int distance, FftwComplex* in,
                        FftwComplex* out, int sign, unsigned flags) {
    return fftw_plan_many_dft(1, &length, count, in, nullptr, stride, distance, out, nullptr,
                              stride, distance, sign, flags);
  }
  static Plan lines_r2c(int length, int count, double* in, int in_distance, FftwComplex* out,
                        int out_distance, unsigned flags) {
    return fftw_plan_many_dft_r2c(1, &length, count, in, nullptr, 1, in_distance, out, nullptr, 1,
                                  out_distance, flags);
  }
  static void destroy(Plan plan) { fftw_destroy_plan(plan); }
};

template <>
struct Api<float> {
  using Plan = fftwf_plan;
  using FftwComplex = fftwf_complex;
  static void* malloc(std::size_t bytes) { return fftwf_malloc(bytes); }
  static void free(void* pointer) { fftwf_free(pointer); }
  static void plan_with_threads(int n) { fftwf_plan_with_nthreads(n); }
  static int alignment_of(const float* pointer) {
    return fftwf_alignment_of(const_cast<float*>(pointer));
  }
  static Plan many_r2c(int rank, const int* n, int howmany, float* in, FftwComplex* out,
                       unsigned flags) {
    return fftwf_plan_many_dft_r2c(rank, n, howmany, in, nullptr, 1, n[0] * n[1], out, nullptr, 1,
                                   n[0] * (n[1] / 2 + 1), flags);
  }
  static Plan many_c2r(int rank, const int* n, int howmany, FftwComplex* in, float* out,
                       unsigned flags) {
    return fftwf_plan_many_dft_c2r(rank, n, howmany, in, nullptr, 1, n[0] * (n[1] / 2 + 1), out,
                                   nullptr, 1, n[0] * n[1], flags);
  }
  static Plan many_c2c(int rank, const int* n, int howmany, FftwComplex* in, FftwComplex* out,
                       int sign, unsigned flags) {
    return fftwf_plan_many_dft(rank, n, howmany, in, nullptr, 1, n[0] * n[1], out, nullptr, 1,
                               n[0] * n[1], sign, flags);
  }
  static void execute_r2c(Plan plan, float* in, FftwComplex* out) {
    fftwf_execute_dft_r2c(plan, in, out);
  }
  static void execute_c2r(Plan plan, FftwComplex* in, float* out) {
    fftwf_execute_dft_c2r(plan, in, out);
  }
  static void execute_c2c(Plan plan, FftwComplex* in, FftwComplex* out) {
    fftwf_execute_dft(plan, in, out);
  }
  static Plan lines_c2c(int length, int count, int stride, int distance, FftwComplex* in,
                        FftwComplex* out, int sign, unsigned flags) {
    return fftwf_plan_many_dft(1, &length, count, in, nullptr, stride, distance, out, nullptr,
                               stride, distance, sign, flags);
  }
  static Plan lines_r2c(int length, int count, float* in, int in_distance, FftwComplex* out,
                        int out_distance, unsigned flags) {
    return fftwf_plan_many_dft_r2c(1, &length, count, in, nullptr, 1, in_distance, out, nullptr, 1,
                                   out_distance, flags);
  }
  static void destroy(Plan plan) { fftwf_destroy_plan(plan); }
};

// An FFTW-aligned array that frees itself.
template <class Real, class T>
struct AlignedArray {
  explicit AlignedArray(std::size_t count)
      : data(static_cast<T*>(Api<Real>::malloc(sizeof(T) * std::max<std::size_t>(count, 1)))),
        size(count) {
    if (!data) throw std::bad_alloc();
  }
  ~AlignedArray() { Api<Real>::free(data); }
  AlignedArray(const AlignedArray&) = delete;
  AlignedArray& operator=(const AlignedArray&) = delete;
  T* data;
  std::size_t size;
};

void check_shape(int height, int width, int batch) {
  if (height <= 0 || width <= 0 || batch <= 0)
    throw InternalError("FFT shape and batch must be positive");
}

}  // namespace

namespace {
constexpr std::size_t kHugePage = std::size_t(2) << 20;
constexpr std::size_t kSimd = 64;
std::align_val_t storage_alignment(std::size_t bytes) {
  return std::align_val_t(bytes >= 4 * kHugePage ? kHugePage : kSimd);
}
}  // namespace

void* allocate_fft_storage(std::size_t bytes) {
  const auto alignment = storage_alignment(bytes);
  void* pointer = ::operator new(std::max<std::size_t>(bytes, 1), alignment);
  if (std::size_t(alignment) == kHugePage)
    madvise(pointer, bytes / kHugePage * kHugePage, MADV_HUGEPAGE);  // a hint
  return pointer;
}

void free_fft_storage(void* pointer, std::size_t bytes) noexcept {
  ::operator delete(pointer, storage_alignment(bytes));
}

void set_threads(int threads) {
  g_threads = std::max(0, threads);
}
int threads() {
  return effective_threads();
}
std::string export_float_wisdom() {
  std::lock_guard lock(planner_mutex());
  char* text = fftwf_export_wisdom_to_string();
  if (!text) return {};
  std::string result(text);
  std::free(text);
  return result;
}

void forget_float_wisdom() {
  std::lock_guard lock(planner_mutex());
  fftwf_forget_wisdom();
}

bool import_float_wisdom(const std::string& text) {
  std::lock_guard lock(planner_mutex());
  ensure_threads_initialised();  // wisdom names the threaded solvers, registered by this
  return fftwf_import_wisdom_from_string(text.c_str()) != 0;
}

// ---------------------------------------------------------------------------------------------
template <class Real>
struct RealFft2d<Real>::Plans {
  using A = Api<Real>;
  typename A::Plan forward = nullptr;
  typename A::Plan inverse = nullptr;
  // Planning buffers; also the staging area for arrays whose alignment differs from theirs.
  AlignedArray<Real, Real> real;
  AlignedArray<Real, typename A::FftwComplex> spectrum;
  mutable std::mutex staging_mutex;
  Plans(std::size_t real_size, std::size_t spectrum_size)
      : real(real_size), spectrum(spectrum_size) {}
  ~Plans() {
    if (forward) A::destroy(forward);
    if (inverse) A::destroy(inverse);
  }
};

template <class Real>
RealFft2d<Real>::RealFft2d(int height, int width, int batch, Planning planning)
    : height_(height), width_(width), batch_(batch) {
  check_shape(height, width, batch);
  using A = Api<Real>;
  plans_ = std::make_unique<Plans>(real_size(), spectrum_size());
  const int n[2] = {height, width};
  std::lock_guard lock(planner_mutex());
  ensure_threads_initialised();
  A::plan_with_threads(effective_threads());
  plans_->forward =
      A::many_r2c(2, n, batch, plans_->real.data, plans_->spectrum.data, planner_flags(planning));
  plans_->inverse =
      A::many_c2r(2, n, batch, plans_->spectrum.data, plans_->real.data, planner_flags(planning));
  if (!plans_->forward || !plans_->inverse) throw RuntimeError("FFTW planning failed");
}

template <class Real>
RealFft2d<Real>::~RealFft2d() = default;
template <class Real>
RealFft2d<Real>::RealFft2d(RealFft2d&&) noexcept = default;
template <class Real>
RealFft2d<Real>& RealFft2d<Real>::operator=(RealFft2d&&) noexcept = default;

template <class Real>
void RealFft2d<Real>::forward(const Real* real, Complex* spectrum) const {
  using A = Api<Real>;
  auto* out = reinterpret_cast<typename A::FftwComplex*>(spectrum);
  const int planned = A::alignment_of(plans_->real.data);
  if (A::alignment_of(real) == planned &&
      A::alignment_of(reinterpret_cast<const Real*>(spectrum)) == planned) {
    // r2c does not modify its input, so the const_cast is safe.
    A::execute_r2c(plans_->forward, const_cast<Real*>(real), out);
    return;
  }
  std::lock_guard lock(plans_->staging_mutex);
  std::memcpy(plans_->real.data, real, sizeof(Real) * real_size());
  A::execute_r2c(plans_->forward, plans_->real.data, plans_->spectrum.data);
  std::memcpy(static_cast<void*>(spectrum), plans_->spectrum.data,
              sizeof(Complex) * spectrum_size());
}

template <class Real>
void RealFft2d<Real>::inverse(Complex* spectrum, Real* real) const {
  using A = Api<Real>;
  auto* in = reinterpret_cast<typename A::FftwComplex*>(spectrum);
  const int planned = A::alignment_of(plans_->real.data);
  if (A::alignment_of(real) == planned &&
      A::alignment_of(reinterpret_cast<const Real*>(spectrum)) == planned) {
    A::execute_c2r(plans_->inverse, in, real);
    return;
  }
  std::lock_guard lock(plans_->staging_mutex);
  std::memcpy(plans_->spectrum.data, spectrum, sizeof(Complex) * spectrum_size());
  A::execute_c2r(plans_->inverse, plans_->spectrum.data, plans_->real.data);
  std::memcpy(real, plans_->real.data, sizeof(Real) * real_size());
}

// ---------------------------------------------------------------------------------------------
template <class Real>
struct ComplexFft2d<Real>::Plans {
  using A = Api<Real>;
  typename A::Plan forward = nullptr;
  typename A::Plan inverse = nullptr;
  AlignedArray<Real, typename A::FftwComplex> in;
  AlignedArray<Real, typename A::FftwComplex> out;
  mutable std::mutex staging_mutex;
  explicit Plans(std::size_t size) : in(size), out(size) {}
  ~Plans() {
    if (forward) A::destroy(forward);
    if (inverse) A::destroy(inverse);
  }
};

template <class Real>
ComplexFft2d<Real>::ComplexFft2d(int height, int width, int batch, Planning planning)
    : height_(height), width_(width), batch_(batch) {
  check_shape(height, width, batch);
  using A = Api<Real>;
  plans_ = std::make_unique<Plans>(size());
  const int n[2] = {height, width};
  std::lock_guard lock(planner_mutex());
  ensure_threads_initialised();
  A::plan_with_threads(effective_threads());
  plans_->forward = A::many_c2c(2, n, batch, plans_->in.data, plans_->out.data, FFTW_FORWARD,
                                planner_flags(planning));
  plans_->inverse = A::many_c2c(2, n, batch, plans_->in.data, plans_->out.data, FFTW_BACKWARD,
                                planner_flags(planning));
  if (!plans_->forward || !plans_->inverse) throw RuntimeError("FFTW planning failed");
}

template <class Real>
ComplexFft2d<Real>::~ComplexFft2d() = default;
template <class Real>
ComplexFft2d<Real>::ComplexFft2d(ComplexFft2d&&) noexcept = default;
template <class Real>
ComplexFft2d<Real>& ComplexFft2d<Real>::operator=(ComplexFft2d&&) noexcept = default;

namespace {
// Executes a c2c plan planned out-of-place, on any arrays: aligned distinct arrays go straight
// through; in-place or misaligned calls are staged through the plan's own buffers.
template <class Real, class PlansT>
void execute_complex(typename Api<Real>::Plan plan, PlansT& plans, const std::complex<Real>* in,
                     std::complex<Real>* out, std::size_t size) {
  using A = Api<Real>;
  const int planned = A::alignment_of(reinterpret_cast<Real*>(plans.in.data));
  const bool aligned = A::alignment_of(reinterpret_cast<const Real*>(in)) == planned &&
                       A::alignment_of(reinterpret_cast<const Real*>(out)) == planned;
  if (aligned && in != out) {
    // FFTW may not modify the input of an out-of-place c2c transform (FFTW_PRESERVE_INPUT is the
    // default for c2c), so the const_cast is safe.
    A::execute_c2c(plan,
                   reinterpret_cast<typename A::FftwComplex*>(const_cast<std::complex<Real>*>(in)),
                   reinterpret_cast<typename A::FftwComplex*>(out));
    return;
  }
  std::lock_guard lock(plans.staging_mutex);
  std::memcpy(plans.in.data, in, sizeof(std::complex<Real>) * size);
  A::execute_c2c(plan, plans.in.data, plans.out.data);
  std::memcpy(static_cast<void*>(out), plans.out.data, sizeof(std::complex<Real>) * size);
}
}  // namespace

template <class Real>
void ComplexFft2d<Real>::forward(const Complex* in, Complex* out) const {
  execute_complex<Real>(plans_->forward, *plans_, in, out, size());
}

template <class Real>
void ComplexFft2d<Real>::inverse(const Complex* in, Complex* out) const {
  execute_complex<Real>(plans_->inverse, *plans_, in, out, size());
}

// ---------------------------------------------------------------------------------------------
template <class Real>
struct ComplexFftLines<Real>::Plan {
  typename Api<Real>::Plan plan = nullptr;
  ~Plan() {
    if (plan) Api<Real>::destroy(plan);
  }
};

template <class Real>
ComplexFftLines<Real>::ComplexFftLines(int length, int count, int stride, int distance,
                                       Direction direction, Placement placement, Planning planning,
                                       std::size_t offset)
    : length_(length), count_(count), stride_(stride), distance_(distance), placement_(placement) {
  if (length <= 0 || count <= 0 || stride <= 0 || distance <= 0)
    throw InternalError("ComplexFftLines: bad layout");
  using A = Api<Real>;
  const std::size_t extent =
      std::size_t(count - 1) * distance + std::size_t(length - 1) * stride + 1;
  // FFTW's allocations are aligned for its widest SIMD; `offset` reproduces the caller's
  // position past such a boundary.
  const std::size_t shift = planning == Planning::measure ? offset : 0;
  AlignedArray<Real, typename A::FftwComplex> in(extent + shift), out(extent + shift);
  plan_ = std::make_unique<Plan>();
  std::lock_guard lock(planner_mutex());
  ensure_threads_initialised();
  A::plan_with_threads(1);  // deterministic, and callers parallelise over lines or directions
  auto* source = in.data + shift;
  auto* target = placement == Placement::in_place ? source : out.data + shift;
  const unsigned flags =
      planning == Planning::measure ? FFTW_MEASURE : FFTW_ESTIMATE | FFTW_UNALIGNED;
  plan_->plan = A::lines_c2c(length, count, stride, distance, source, target,
                             direction == Direction::forward ? FFTW_FORWARD : FFTW_BACKWARD, flags);
  if (!plan_->plan) throw RuntimeError("FFTW planning failed (lines)");
  if (planning == Planning::measure) alignment_ = A::alignment_of(reinterpret_cast<Real*>(source));
}

template <class Real>
ComplexFftLines<Real>::~ComplexFftLines() = default;
template <class Real>
ComplexFftLines<Real>::ComplexFftLines(ComplexFftLines&&) noexcept = default;

template <class Real>
void ComplexFftLines<Real>::execute(const Complex* in, Complex* out) const {
  using A = Api<Real>;
  if ((in == out) != (placement_ == Placement::in_place))
    throw InternalError("ComplexFftLines: placement differs from the plan");
  if (alignment_ >= 0 && (A::alignment_of(reinterpret_cast<const Real*>(in)) != alignment_ ||
                          A::alignment_of(reinterpret_cast<const Real*>(out)) != alignment_))
    throw InternalError("ComplexFftLines: array alignment differs from the measured plan");
  // Out-of-place c2c transforms leave their input intact.
  A::execute_c2c(plan_->plan, reinterpret_cast<typename A::FftwComplex*>(const_cast<Complex*>(in)),
                 reinterpret_cast<typename A::FftwComplex*>(out));
}

template <class Real>
struct RealFftLines<Real>::Plan {
  typename Api<Real>::Plan plan = nullptr;
  ~Plan() {
    if (plan) Api<Real>::destroy(plan);
  }
};

template <class Real>
RealFftLines<Real>::RealFftLines(int length, int count, int in_distance, int out_distance)
    : length_(length), count_(count), in_distance_(in_distance), out_distance_(out_distance) {
  if (length <= 0 || count <= 0 || in_distance < length || out_distance < length / 2 + 1)
    throw InternalError("RealFftLines: bad layout");
  using A = Api<Real>;
  AlignedArray<Real, Real> in(std::size_t(count) * in_distance);
  AlignedArray<Real, typename A::FftwComplex> out(std::size_t(count) * out_distance);
  plan_ = std::make_unique<Plan>();
  std::lock_guard lock(planner_mutex());
  ensure_threads_initialised();
  A::plan_with_threads(1);
  plan_->plan = A::lines_r2c(length, count, in.data, in_distance, out.data, out_distance,
                             FFTW_ESTIMATE | FFTW_UNALIGNED);
  if (!plan_->plan) throw RuntimeError("FFTW planning failed (real lines)");
}

template <class Real>
RealFftLines<Real>::~RealFftLines() = default;
template <class Real>
RealFftLines<Real>::RealFftLines(RealFftLines&&) noexcept = default;

template <class Real>
void RealFftLines<Real>::execute(const Real* in, Complex* out) const {
  using A = Api<Real>;
  A::execute_r2c(plan_->plan, const_cast<Real*>(in),
                 reinterpret_cast<typename A::FftwComplex*>(out));
}

template class RealFft2d<float>;
template class RealFft2d<double>;
template class ComplexFft2d<float>;
template class ComplexFft2d<double>;
template class ComplexFftLines<float>;
template class ComplexFftLines<double>;
template class RealFftLines<float>;
template class RealFftLines<double>;

}  // namespace lwir::fft
