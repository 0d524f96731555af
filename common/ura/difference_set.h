#pragma once
// Cyclic (v, k, lambda) difference sets: Singer's construction and exact property checks.
#include <cstdint>
#include <vector>

namespace lwir::ura {

struct DifferenceSet {
  std::uint64_t v = 0;                  // modulus
  std::uint64_t k = 0;                  // size
  std::uint64_t lambda = 0;             // times each nonzero residue occurs as a difference
  std::vector<std::uint64_t> elements;  // ascending, in [0, v)
};

// Singer (q^2+q+1, q+1, 1) set for a prime power q: D = { i mod v : Tr(alpha^i) = 0 } with alpha
// primitive in GF(q^3) and Tr the relative trace to GF(q) (physics notes section 1).
DifferenceSet singer_difference_set(std::uint64_t q);

// Number of times each residue d in [0, v) occurs as a - b (mod v), a, b in the set, a != b.
std::vector<std::uint64_t> difference_counts(std::uint64_t v,
                                             const std::vector<std::uint64_t>& elements);
// Every nonzero residue occurs exactly lambda times.
bool has_difference_property(const DifferenceSet& set);

}  // namespace lwir::ura
