#pragma once
// Integer helpers for the finite-field and difference-set code: primality, factorisation,
// prime-power decomposition and modular powers, all exact in 64-bit arithmetic.
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace lwir::ura {

struct PrimePower {
  std::uint64_t prime = 0;
  std::uint32_t exponent = 0;
};

bool is_prime(std::uint64_t n);
// Prime factors with multiplicity, ascending, by trial division (n < 2^62).
std::vector<PrimePower> factorize(std::uint64_t n);
// q = p^n with p prime, or nullopt.
std::optional<PrimePower> as_prime_power(std::uint64_t q);
std::uint64_t gcd(std::uint64_t a, std::uint64_t b);
// Checked integer power; throws std::overflow_error past 2^63.
std::uint64_t integer_power(std::uint64_t base, std::uint32_t exponent);
// (a mod m + m) mod m for signed a.
inline std::int64_t positive_modulo(std::int64_t a, std::int64_t m) {
  return ((a % m) + m) % m;
}

}  // namespace lwir::ura
