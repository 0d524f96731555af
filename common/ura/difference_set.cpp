#include "common/ura/difference_set.h"

#include <stdexcept>
#include <string>

#include "common/core/errors.h"
#include "common/ura/galois_field.h"
#include "common/ura/number_theory.h"

namespace lwir::ura {

DifferenceSet singer_difference_set(std::uint64_t q) {
  const auto prime_power = as_prime_power(q);
  if (!prime_power) throw InternalError(std::to_string(q) + " is not a prime power");
  const GaloisField field(static_cast<std::uint32_t>(prime_power->prime),
                          3 * prime_power->exponent);  // GF(q^3)

  DifferenceSet set;
  set.v = q * q + q + 1;
  set.k = q + 1;
  set.lambda = 1;
  // alpha^v lies in GF(q)*, so Tr(alpha^(i+v)) = alpha^v Tr(alpha^i): zero-ness depends on i mod v.
  GaloisField::Element alpha_power = field.one();
  for (std::uint64_t i = 0; i < set.v; ++i) {
    if (field.is_zero(relative_trace(field, alpha_power, 3))) set.elements.push_back(i);
    alpha_power = field.multiply_by_generator(alpha_power);
  }
  if (set.elements.size() != set.k)
    throw InternalError("Singer construction produced " + std::to_string(set.elements.size()) +
                        " elements instead of q+1");
  return set;
}

std::vector<std::uint64_t> difference_counts(std::uint64_t v,
                                             const std::vector<std::uint64_t>& elements) {
  std::vector<std::uint64_t> counts(v, 0);
  for (auto a : elements)
    for (auto b : elements)
      if (a != b) ++counts[(a + v - b) % v];
  return counts;
}

bool has_difference_property(const DifferenceSet& set) {
  if (set.elements.size() != set.k) return false;
  const auto counts = difference_counts(set.v, set.elements);
  for (std::uint64_t d = 1; d < set.v; ++d)
    if (counts[d] != set.lambda) return false;
  return true;
}

}  // namespace lwir::ura
