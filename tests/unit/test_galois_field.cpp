#include <catch2/catch.hpp>
#include <random>

#include "common/ura/galois_field.h"
#include "common/ura/number_theory.h"

using namespace lwir::ura;

TEST_CASE("the generator has multiplicative order exactly p^m - 1", "[galois_field]") {
  // Brute force: walk the powers of x and find the first return to 1.
  for (auto [p, m] : std::vector<std::pair<std::uint32_t, std::uint32_t>>{
           {2, 1}, {3, 1}, {7, 1}, {2, 3}, {2, 6}, {3, 3}, {5, 2}, {3, 6}, {7, 3}, {2, 9}}) {
    INFO("GF(" << p << "^" << m << ")");
    const GaloisField field(p, m);
    const std::uint64_t group_order = field.order() - 1;
    auto element = field.generator();
    std::uint64_t order = 1;
    while (element != field.one()) {
      element = field.multiply_by_generator(element);
      ++order;
      REQUIRE(order <= group_order);
    }
    CHECK(order == group_order);
  }
}

TEST_CASE("field axioms hold on random elements", "[galois_field]") {
  std::mt19937_64 random(7);
  for (auto [p, m] :
       std::vector<std::pair<std::uint32_t, std::uint32_t>>{{2, 8}, {5, 3}, {107, 3}}) {
    const GaloisField field(p, m);
    auto draw = [&] {
      GaloisField::Element element(m);
      for (auto& c : element) c = static_cast<std::uint32_t>(random() % p);
      return element;
    };
    for (int trial = 0; trial < 50; ++trial) {
      const auto a = draw(), b = draw(), c = draw();
      CHECK(field.multiply(a, field.add(b, c)) ==
            field.add(field.multiply(a, b), field.multiply(a, c)));
      CHECK(field.multiply(a, b) == field.multiply(b, a));
      CHECK(field.multiply(field.multiply(a, b), c) == field.multiply(a, field.multiply(b, c)));
      CHECK(field.multiply_by_generator(a) == field.multiply(a, field.generator()));
      if (!field.is_zero(a)) CHECK(field.multiply(a, field.inverse(a)) == field.one());
      // Fermat: a^(p^m) = a.
      CHECK(field.power(a, field.order()) == a);
    }
  }
}

TEST_CASE("the relative trace maps GF(q^3) onto GF(q) with a kernel of q^2 elements",
          "[galois_field]") {
  for (auto [p, n] : std::vector<std::pair<std::uint32_t, std::uint32_t>>{
           {2, 1}, {3, 1}, {2, 2}, {5, 1}, {3, 2}, {2, 3}}) {
    const std::uint64_t q = integer_power(p, n);
    INFO("q = " << q);
    const GaloisField field(p, 3 * n);
    std::uint64_t zeros = 1;  // the zero element
    auto element = field.one();
    for (std::uint64_t i = 0; i + 1 < field.order(); ++i) {
      const auto trace = relative_trace(field, element, 3);
      CHECK(field.power(trace, q) == trace);  // lies in the subfield GF(q)
      if (field.is_zero(trace)) ++zeros;
      element = field.multiply_by_generator(element);
    }
    CHECK(zeros == q * q);
  }
}
