#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "common/ura/circulant_operator.h"

using namespace lwir::ura;

namespace {
std::vector<double> random_scene(std::size_t size, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> scene(size);
  for (auto& value : scene) value = uniform(random);
  return scene;
}
}  // namespace

TEST_CASE("U^-1 (U x) = x to 1e-10 for the paper and demo patterns", "[bccb]") {
  for (const auto& aperture : {singer_ura(107, 127, 91), singer_ura(25, 31, 21), mura(37)}) {
    INFO(lwir::name_of(aperture.family, lwir::ura::kApertureFamilyNames)
         << " " << aperture.width << "x" << aperture.height);
    const IdealCodedApertureSystem<double> system(aperture);
    const auto scene = random_scene(system.size(), 11);
    std::vector<double> sensor(system.size()), decoded(system.size());
    system.image(scene.data(), sensor.data());
    system.decode(sensor.data(), decoded.data());
    double error = 0;
    for (std::size_t i = 0; i < scene.size(); ++i)
      error = std::max(error, std::abs(decoded[i] - scene[i]));
    CHECK(error < 1e-10);
    CHECK(decoder_error(aperture) < 1e-12);
  }
}

TEST_CASE("the FFT convolution equals the dense BCCB matrix product", "[bccb]") {
  const auto aperture = singer_ura(16, 21, 13);
  const int w = aperture.width, h = aperture.height;
  const IdealCodedApertureSystem<double> system(aperture);
  const auto scene = random_scene(system.size(), 3);
  std::vector<double> sensor(system.size());
  system.image(scene.data(), sensor.data());
  for (int py = 0; py < h; ++py)
    for (int px = 0; px < w; ++px) {
      double dense = 0;  // U[p][i] = pattern[(p - i) mod n]
      for (int iy = 0; iy < h; ++iy)
        for (int ix = 0; ix < w; ++ix)
          dense += aperture.pattern[(((py - iy) % h + h) % h) * w + ((px - ix) % w + w) % w] *
                   scene[iy * w + ix];
      REQUIRE(sensor[py * w + px] == Approx(dense).margin(1e-12));
    }
}

TEST_CASE("the URA spectrum is flat: |A(f)|^2 = k - lambda off DC, A(0) = k", "[bccb]") {
  const auto aperture = singer_ura(107, 127, 91);
  const CirculantOperator2d<double> op(
      aperture.height, aperture.width,
      std::vector<double>(aperture.pattern.begin(), aperture.pattern.end()));
  const auto& spectrum = op.kernel_spectrum();
  CHECK(spectrum[0].real() == Approx(108));
  for (std::size_t i = 1; i < spectrum.size(); ++i)
    REQUIRE(std::norm(spectrum[i]) == Approx(107).epsilon(1e-10));
}

TEST_CASE("single precision operators agree with double to float accuracy", "[bccb]") {
  const auto aperture = singer_ura(25, 31, 21);
  const IdealCodedApertureSystem<float> single(aperture);
  const IdealCodedApertureSystem<double> reference(aperture);
  const auto scene = random_scene(single.size(), 5);
  const std::vector<float> scene_float(scene.begin(), scene.end());
  std::vector<float> sensor(single.size()), decoded(single.size());
  single.image(scene_float.data(), sensor.data());
  single.decode(sensor.data(), decoded.data());
  for (std::size_t i = 0; i < scene.size(); ++i)
    REQUIRE(decoded[i] == Approx(scene[i]).margin(1e-5));
}
