#include <catch2/catch.hpp>

#include "common/ura/number_theory.h"

using namespace lwir::ura;

TEST_CASE("primality and factorisation agree with known values", "[number_theory]") {
  CHECK(is_prime(2));
  CHECK(is_prime(107));
  CHECK(is_prime(757));
  CHECK_FALSE(is_prime(1));
  CHECK_FALSE(is_prime(91));
  CHECK_FALSE(is_prime(11557));
  const auto factors = factorize(11557);  // 127 * 7 * 13
  REQUIRE(factors.size() == 3);
  CHECK(factors[0].prime == 7);
  CHECK(factors[1].prime == 13);
  CHECK(factors[2].prime == 127);
  const auto powers = factorize(107ull * 107 * 107 - 1);
  std::uint64_t product = 1;
  for (const auto& f : powers) {
    CHECK(is_prime(f.prime));
    for (std::uint32_t e = 0; e < f.exponent; ++e) product *= f.prime;
  }
  CHECK(product == 107ull * 107 * 107 - 1);
}

TEST_CASE("prime powers are recognised", "[number_theory]") {
  for (std::uint64_t q : {2, 3, 4, 5, 7, 8, 9, 16, 25, 27, 49, 107, 121, 125, 128, 343}) {
    INFO("q = " << q);
    CHECK(as_prime_power(q).has_value());
  }
  for (std::uint64_t q : {0, 1, 6, 10, 12, 15, 100, 108}) {
    INFO("q = " << q);
    CHECK_FALSE(as_prime_power(q).has_value());
  }
  const auto power = as_prime_power(243);
  REQUIRE(power);
  CHECK(power->prime == 3);
  CHECK(power->exponent == 5);
}
