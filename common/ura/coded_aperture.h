#pragma once
// A 2-D coded-aperture pattern with its exact correlation decoder: the Singer URA folded by the
// CRT, or the square MURA of Gottesman & Fenimore (1989). Arrays are row-major [height][width].
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/core/named_enum.h"
#include "common/ura/difference_set.h"

namespace lwir::ura {

// singer: Singer's difference set folded by the CRT; mura: the square MURA; single: one
// aperture (a lens or pinhole camera).
enum class ApertureFamily { singer, mura, single };
inline constexpr EnumNames<ApertureFamily, 3> kApertureFamilyNames{
    {{ApertureFamily::singer, "singer"},
     {ApertureFamily::mura, "mura"},
     {ApertureFamily::single, "single"}}};

struct CodedAperture {
  ApertureFamily family = ApertureFamily::singer;
  int width = 0;                      // r, along x
  int height = 0;                     // s, along y
  std::vector<std::uint8_t> pattern;  // 1 = open
  // Exact inverse under periodic correlation: sum_m decoder[m] pattern[m + t] = delta(t).
  std::vector<double> decoder;
  // Parameters of the underlying cyclic set (singer) or of the MURA (mura: v = p^2, k = open
  // cells).
  std::uint64_t order = 0;       // q (singer) or p (mura)
  DifferenceSet difference_set;  // singer only; empty for mura

  std::size_t open_cells() const;
  bool single_aperture() const { return family == ApertureFamily::single; }
};

// Pairs (width, height) with width * height = v, gcd = 1, both >= 2; ascending width.
std::vector<std::pair<int, int>> coprime_shapes(std::uint64_t v);
// The coprime shape whose aspect width/height is nearest target_aspect in log ratio; throws
// std::invalid_argument when v has no coprime factorisation (v a prime power).
std::pair<int, int> coprime_shape_nearest_aspect(std::uint64_t v, double target_aspect);

// Folds index n to cell (n mod width, n mod height) (Chinese remainder theorem). The 2-D periodic
// autocorrelation of the result is (k - lambda) delta + lambda, like the 1-D sequence.
CodedAperture singer_ura(std::uint64_t q, int width, int height);

// Square MURA of prime order p = 1 (mod 4).
CodedAperture mura(std::uint64_t p);

// One open cell, (0, 0), in a width x height grid: the mosaic then holds a single aperture at its
// centre, on the optical axis. It is the aperture of a lens or pinhole camera: each direction is
// imaged onto its own cell (ideally F = gain x identity), and the exact decoder is the identity.
CodedAperture single_aperture(int width, int height);

// Periodic 2-D cross-correlation c[t] = sum_m a[m] b[m + t] (direct, for checks).
std::vector<double> periodic_correlation(const std::vector<double>& a, const std::vector<double>& b,
                                         int width, int height);

// The (2 width - 1) x (2 height - 1) mosaic. Its centre cell (width - 1, height - 1) holds
// pattern cell (0, 0): mosaic[my][mx] = pattern[(my + 1) mod height][(mx + 1) mod width]. With this
// origin, sensor cell p under direction-grid index i sees mosaic cell p - i + (width - 1), so the
// ideal imaging matrix is the plain cyclic convolution with the pattern (docs/conventions.md).
std::vector<std::uint8_t> mosaic(const CodedAperture& aperture);

}  // namespace lwir::ura
