#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include "common/fft/fft.h"

using namespace lwir::fft;

namespace {

// Direct 2-D DFT with exp(-2 pi i (ky y / H + kx x / W)).
std::vector<std::complex<double>> naive_dft(const std::vector<std::complex<double>>& in, int h,
                                            int w) {
  std::vector<std::complex<double>> out(in.size());
  for (int ky = 0; ky < h; ++ky)
    for (int kx = 0; kx < w; ++kx) {
      std::complex<double> sum = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          sum += in[y * w + x] *
                 std::polar(1.0, -2 * std::numbers::pi * (double(ky) * y / h + double(kx) * x / w));
      out[ky * w + kx] = sum;
    }
  return out;
}

template <class Real>
void check_real_transform(int h, int w, int batch, double tolerance) {
  RealFft2d<Real> fft(h, w, batch);
  std::mt19937 random(h * 131 + w);
  std::uniform_real_distribution<double> uniform(-1, 1);
  std::vector<Real> real(fft.real_size());
  for (auto& value : real) value = static_cast<Real>(uniform(random));
  std::vector<std::complex<Real>> spectrum(fft.spectrum_size());
  fft.forward(real.data(), spectrum.data());
  for (int b = 0; b < batch; ++b) {
    std::vector<std::complex<double>> image(std::size_t(h) * w);
    for (std::size_t i = 0; i < image.size(); ++i) image[i] = real[b * image.size() + i];
    const auto expected = naive_dft(image, h, w);
    for (int ky = 0; ky < h; ++ky)
      for (int kx = 0; kx < fft.spectrum_width(); ++kx) {
        const auto got = spectrum[(std::size_t(b) * h + ky) * fft.spectrum_width() + kx];
        REQUIRE(std::abs(std::complex<double>(got) - expected[ky * w + kx]) < tolerance);
      }
  }
  std::vector<Real> back(fft.real_size());
  fft.inverse(spectrum.data(), back.data());
  for (std::size_t i = 0; i < back.size(); ++i)
    REQUIRE(back[i] / Real(h * w) == Approx(real[i]).margin(tolerance));
}

}  // namespace

TEST_CASE("real 2-D FFT matches a direct DFT and inverts", "[fft]") {
  check_real_transform<double>(7, 9, 1, 1e-10);
  check_real_transform<double>(21, 31, 3, 1e-10);
  check_real_transform<float>(13, 8, 2, 1e-4);
}

TEST_CASE("complex 2-D FFT matches a direct DFT, in place and misaligned", "[fft]") {
  const int h = 6, w = 10;
  ComplexFft2d<double> fft(h, w);
  std::mt19937 random(1);
  std::normal_distribution<double> normal;
  // One extra element so that data() + 1 is misaligned for FFTW's SIMD paths.
  std::vector<std::complex<double>> storage(h * w + 1);
  for (auto& value : storage) value = {normal(random), normal(random)};
  std::complex<double>* data = storage.data() + 1;
  const std::vector<std::complex<double>> input(data, data + h * w);
  const auto expected = naive_dft(input, h, w);
  fft.forward(data, data);  // in place
  for (int i = 0; i < h * w; ++i) REQUIRE(std::abs(data[i] - expected[i]) < 1e-10);
  fft.inverse(data, data);
  for (int i = 0; i < h * w; ++i) REQUIRE(std::abs(data[i] / double(h * w) - input[i]) < 1e-12);
}

TEST_CASE("plans made with several threads give the same result", "[fft]") {
  set_threads(2);
  RealFft2d<double> threaded(64, 96);
  set_threads(1);
  RealFft2d<double> serial(64, 96);
  set_threads(0);
  std::vector<double> image(64 * 96);
  for (std::size_t i = 0; i < image.size(); ++i) image[i] = std::sin(0.37 * double(i));
  std::vector<std::complex<double>> a(threaded.spectrum_size()), b(serial.spectrum_size());
  threaded.forward(image.data(), a.data());
  serial.forward(image.data(), b.data());
  for (std::size_t i = 0; i < a.size(); ++i) REQUIRE(std::abs(a[i] - b[i]) < 1e-9);
}
