#include "common/ura/coded_aperture.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/core/errors.h"
#include "common/ura/number_theory.h"

namespace lwir::ura {

std::size_t CodedAperture::open_cells() const {
  std::size_t count = 0;
  for (auto cell : pattern) count += cell;
  return count;
}

std::vector<std::pair<int, int>> coprime_shapes(std::uint64_t v) {
  std::vector<std::pair<int, int>> shapes;
  for (std::uint64_t width = 2; width <= v / 2; ++width) {
    if (v % width != 0) continue;
    const std::uint64_t height = v / width;
    if (height >= 2 && gcd(width, height) == 1)
      shapes.emplace_back(static_cast<int>(width), static_cast<int>(height));
  }
  return shapes;
}

std::pair<int, int> coprime_shape_nearest_aspect(std::uint64_t v, double target_aspect) {
  const auto shapes = coprime_shapes(v);
  if (shapes.empty())
    throw InternalError("v = " + std::to_string(v) +
                        " is a prime power: it has no coprime factorisation r x s");
  std::pair<int, int> best = shapes.front();
  double best_distance = std::numeric_limits<double>::infinity();
  for (const auto& shape : shapes) {
    const double distance =
        std::abs(std::log(static_cast<double>(shape.first) / shape.second / target_aspect));
    if (distance < best_distance) {
      best_distance = distance;
      best = shape;
    }
  }
  return best;
}

CodedAperture singer_ura(std::uint64_t q, int width, int height) {
  CodedAperture aperture;
  aperture.family = ApertureFamily::singer;
  aperture.order = q;
  aperture.difference_set = singer_difference_set(q);
  const auto& set = aperture.difference_set;
  if (width < 2 || height < 2 || static_cast<std::uint64_t>(width) * height != set.v ||
      gcd(width, height) != 1)
    throw InternalError(std::to_string(width) + " x " + std::to_string(height) +
                        " is not a coprime factorisation of v = " + std::to_string(set.v));
  aperture.width = width;
  aperture.height = height;
  aperture.pattern.assign(set.v, 0);
  for (auto n : set.elements) {
    const std::uint64_t x = n % width;
    const std::uint64_t y = n % height;
    aperture.pattern[y * width + x] = 1;
  }
  // g = (a - lambda/k) / (k - lambda) (physics notes section 1).
  const double k = static_cast<double>(set.k);
  const double lambda = static_cast<double>(set.lambda);
  aperture.decoder.resize(set.v);
  for (std::size_t i = 0; i < set.v; ++i)
    aperture.decoder[i] = (aperture.pattern[i] - lambda / k) / (k - lambda);
  return aperture;
}

CodedAperture single_aperture(int width, int height) {
  if (width < 2 || height < 2) throw InternalError("a camera needs at least 2x2 cells");
  CodedAperture aperture;
  aperture.family = ApertureFamily::single;
  aperture.width = width;
  aperture.height = height;
  aperture.pattern.assign(std::size_t(width) * std::size_t(height), 0);
  aperture.decoder.assign(aperture.pattern.size(), 0.0);
  aperture.pattern[0] = 1;
  aperture.decoder[0] = 1.0;
  return aperture;
}

CodedAperture mura(std::uint64_t p) {
  if (!is_prime(p) || p % 4 != 1)
    throw InternalError(std::to_string(p) + " is not a prime of the form 4m + 1");
  const int n = static_cast<int>(p);
  // Quadratic-residue character C_i = +1 if i is a nonzero square mod p, else -1.
  std::vector<int> residue_character(p, -1);
  for (std::uint64_t x = 1; x < p; ++x) residue_character[x * x % p] = 1;

  CodedAperture aperture;
  aperture.family = ApertureFamily::mura;
  aperture.order = p;
  aperture.width = n;
  aperture.height = n;
  aperture.pattern.assign(p * p, 0);
  std::vector<double> balanced(p * p, 0.0);  // G of Gottesman & Fenimore: +1 / -1
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      std::uint8_t open = 0;
      if (x == 0) {
        open = 0;  // A(0, j) = 0
      } else if (y == 0) {
        open = 1;  // A(i, 0) = 1 for i != 0
      } else {
        open = residue_character[x] * residue_character[y] == 1;
      }
      aperture.pattern[y * n + x] = open;
      balanced[y * n + x] = (x == 0 && y == 0) ? 1.0 : (open ? 1.0 : -1.0);
    }
  }
  // sum_m G[m] A[m] = number of open cells = (p^2 - 1) / 2; off-peak sums vanish.
  const double peak = static_cast<double>(p * p - 1) / 2.0;
  aperture.decoder.resize(p * p);
  for (std::size_t i = 0; i < p * p; ++i) aperture.decoder[i] = balanced[i] / peak;
  return aperture;
}

std::vector<double> periodic_correlation(const std::vector<double>& a, const std::vector<double>& b,
                                         int width, int height) {
  std::vector<double> correlation(static_cast<std::size_t>(width) * height, 0.0);
  for (int ty = 0; ty < height; ++ty)
    for (int tx = 0; tx < width; ++tx) {
      double sum = 0.0;
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
          sum += a[y * width + x] * b[((y + ty) % height) * width + (x + tx) % width];
      correlation[ty * width + tx] = sum;
    }
  return correlation;
}

std::vector<std::uint8_t> mosaic(const CodedAperture& aperture) {
  const int mosaic_width = 2 * aperture.width - 1;
  const int mosaic_height = 2 * aperture.height - 1;
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(mosaic_width) * mosaic_height);
  for (int my = 0; my < mosaic_height; ++my)
    for (int mx = 0; mx < mosaic_width; ++mx)
      cells[my * mosaic_width + mx] =
          aperture
              .pattern[((my + 1) % aperture.height) * aperture.width + (mx + 1) % aperture.width];
  return cells;
}

}  // namespace lwir::ura
