#include "common/ura/number_theory.h"

#include <stdexcept>

#include "common/core/errors.h"

namespace lwir::ura {

bool is_prime(std::uint64_t n) {
  if (n < 2) return false;
  for (std::uint64_t d = 2; d * d <= n; ++d)
    if (n % d == 0) return false;
  return true;
}

std::vector<PrimePower> factorize(std::uint64_t n) {
  if (n == 0) throw InternalError("factorize: zero has no factorisation");
  std::vector<PrimePower> factors;
  for (std::uint64_t d = 2; d * d <= n; ++d) {
    if (n % d != 0) continue;
    PrimePower factor{d, 0};
    while (n % d == 0) {
      n /= d;
      ++factor.exponent;
    }
    factors.push_back(factor);
  }
  if (n > 1) factors.push_back({n, 1});
  return factors;
}

std::optional<PrimePower> as_prime_power(std::uint64_t q) {
  if (q < 2) return std::nullopt;
  const auto factors = factorize(q);
  if (factors.size() != 1) return std::nullopt;
  return factors.front();
}

std::uint64_t gcd(std::uint64_t a, std::uint64_t b) {
  while (b != 0) {
    const std::uint64_t t = a % b;
    a = b;
    b = t;
  }
  return a;
}

std::uint64_t integer_power(std::uint64_t base, std::uint32_t exponent) {
  std::uint64_t result = 1;
  for (std::uint32_t i = 0; i < exponent; ++i) {
    if (base != 0 && result > (std::uint64_t{1} << 63) / base)
      throw InternalError("integer_power: result exceeds 2^63");
    result *= base;
  }
  return result;
}

}  // namespace lwir::ura
