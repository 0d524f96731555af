#pragma once
// The project's one FFT wrapper: RAII FFTW plans for float and double, 2-D real<->complex and
// complex<->complex, optionally batched, multi-threaded. Plans are made once and executed many
// times with the new-array interface; misaligned arrays go through an internal aligned buffer.
// Transforms are unnormalised in both directions, as in FFTW: inverse(forward(x)) = N x.
#include <complex>
#include <cstddef>
#include <memory>
#include <new>
#include <string>
#include <vector>

namespace lwir::fft {

// Sets the number of threads used by plans created afterwards (FFTW threads). 0 = all cores.
void set_threads(int threads);
int threads();

enum class Planning { estimate, measure };

// Large arrays (the simulator's FFT grids, hundreds of MB) on transparent huge pages: strided
// column transforms touch a new 4 KiB page at every element, and the TLB misses cost more than
// the arithmetic (docs/simulation.md).
void* allocate_fft_storage(std::size_t bytes);
void free_fft_storage(void* pointer, std::size_t bytes) noexcept;

// Storage aligned to 64 bytes (FFTW's widest SIMD), for arrays run through measured plans.
template <class T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U>&) noexcept {}
  T* allocate(std::size_t count) {
    return static_cast<T*>(allocate_fft_storage(count * sizeof(T)));
  }
  void deallocate(T* pointer, std::size_t count) noexcept {
    free_fft_storage(pointer, count * sizeof(T));
  }
  template <class U>
  bool operator==(const AlignedAllocator<U>&) const noexcept {
    return true;
  }
};
template <class T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

template <class Real>
class RealFft2d {
 public:
  using Complex = std::complex<Real>;
  // `batch` images of height x width, stored contiguously.
  RealFft2d(int height, int width, int batch = 1, Planning planning = Planning::estimate);
  ~RealFft2d();
  RealFft2d(RealFft2d&&) noexcept;
  RealFft2d& operator=(RealFft2d&&) noexcept;

  int height() const { return height_; }
  int width() const { return width_; }
  int batch() const { return batch_; }
  int spectrum_width() const { return width_ / 2 + 1; }
  std::size_t real_size() const { return std::size_t(batch_) * height_ * width_; }
  std::size_t spectrum_size() const { return std::size_t(batch_) * height_ * spectrum_width(); }

  // real [batch][height][width] -> spectrum [batch][height][width/2+1].
  void forward(const Real* real, Complex* spectrum) const;
  // spectrum -> real. The spectrum is overwritten (FFTW's multi-dimensional c2r needs that).
  void inverse(Complex* spectrum, Real* real) const;

 private:
  struct Plans;
  int height_, width_, batch_;
  std::unique_ptr<Plans> plans_;
};

template <class Real>
class ComplexFft2d {
 public:
  using Complex = std::complex<Real>;
  ComplexFft2d(int height, int width, int batch = 1, Planning planning = Planning::estimate);
  ~ComplexFft2d();
  ComplexFft2d(ComplexFft2d&&) noexcept;
  ComplexFft2d& operator=(ComplexFft2d&&) noexcept;

  int height() const { return height_; }
  int width() const { return width_; }
  std::size_t size() const { return std::size_t(batch_) * height_ * width_; }

  // exp(-2 pi i k.x / N); in and out may be the same array.
  void forward(const Complex* in, Complex* out) const;
  // exp(+2 pi i k.x / N), unnormalised.
  void inverse(const Complex* in, Complex* out) const;

 private:
  struct Plans;
  int height_, width_, batch_;
  std::unique_ptr<Plans> plans_;
};

enum class Direction { forward, inverse };

// `count` 1-D complex transforms of `length` points: point j of line i at offset
// i * distance + j * stride (columns of a row-major array: stride = row length, distance = 1;
// rows: stride = 1, distance = row length). Single-threaded, so its bits do not depend on the
// thread count. Unnormalised.
//   Planning::estimate: planned unaligned, runs at any offset into an array, and gives the same
//     bits in every process.
//   Planning::measure: FFTW measures the fastest plan (2.5x faster for the simulator's strided
//     columns; docs/simulation.md). The plan is for arrays that start `offset` elements past a
//     64-byte boundary, and execute() refuses others. Measured plans differ between processes
//     unless the same wisdom is imported first (fft_wisdom.h): then they are the same plans and
//     give the same bits.
template <class Real>
class ComplexFftLines {
 public:
  using Complex = std::complex<Real>;
  enum class Placement { in_place, out_of_place };
  ComplexFftLines(int length, int count, int stride, int distance, Direction direction,
                  Placement placement, Planning planning = Planning::estimate,
                  std::size_t offset = 0);
  ~ComplexFftLines();
  ComplexFftLines(ComplexFftLines&&) noexcept;
  // `in` and `out` share the layout; they must be the same array exactly when planned in place
  // (FFTW's new-array rule).
  void execute(const Complex* in, Complex* out) const;

 private:
  struct Plan;
  int length_, count_, stride_, distance_;
  Placement placement_;
  int alignment_ = -1;  // fftw_alignment_of the planned arrays; -1: any (unaligned plan)
  std::unique_ptr<Plan> plan_;
};

// `count` 1-D real-to-complex forward transforms of `length` points, line i at i * in_distance,
// its length/2 + 1 coefficients at i * out_distance. Unaligned, single-threaded, unnormalised.
template <class Real>
class RealFftLines {
 public:
  using Complex = std::complex<Real>;
  RealFftLines(int length, int count, int in_distance, int out_distance);
  ~RealFftLines();
  RealFftLines(RealFftLines&&) noexcept;
  void execute(const Real* in, Complex* out) const;

 private:
  struct Plan;
  int length_, count_, in_distance_, out_distance_;
  std::unique_ptr<Plan> plan_;
};

extern template class ComplexFftLines<float>;
extern template class ComplexFftLines<double>;
extern template class RealFftLines<float>;
extern template class RealFftLines<double>;
extern template class RealFft2d<float>;
extern template class RealFft2d<double>;
extern template class ComplexFft2d<float>;
extern template class ComplexFft2d<double>;

// Single-precision FFTW wisdom (the measured plans of this process) as text, and its import
// (merged into what the process has; false when FFTW rejects the text).
std::string export_float_wisdom();
bool import_float_wisdom(const std::string& text);
// Forgets this process's single-precision wisdom (plans already made stay valid): a camera's
// wisdom file then holds that camera's plans only.
void forget_float_wisdom();

}  // namespace lwir::fft
