#include "common/ura/galois_field.h"

#include <stdexcept>
#include <string>

#include "common/core/errors.h"
#include "common/ura/number_theory.h"

namespace lwir::ura {

GaloisField::GaloisField(std::uint32_t prime, std::uint32_t degree)
    : prime_(prime), degree_(degree), order_(0) {
  if (!is_prime(prime)) throw InternalError(std::to_string(prime) + " is not prime");
  if (degree == 0) throw InternalError("field degree must be at least 1");
  order_ = integer_power(prime, degree);
  if (order_ > (std::uint64_t{1} << 62)) throw InternalError("field too large");

  // Enumerate monic polynomials x^m + c_{m-1} x^(m-1) + ... + c_0 with c_0 != 0, counting the
  // lower coefficients as base-p digits. If x has order p^m - 1 modulo f, then f is irreducible
  // (the quotient ring has p^m - 1 units) and primitive.
  modulus_.assign(degree_ + 1, 0);
  modulus_[degree_] = 1;
  const std::uint64_t candidates = order_;
  for (std::uint64_t code = 1; code < candidates; ++code) {
    std::uint64_t digits = code;
    for (std::uint32_t i = 0; i < degree_; ++i) {
      modulus_[i] = static_cast<std::uint32_t>(digits % prime_);
      digits /= prime_;
    }
    if (modulus_[0] == 0) continue;
    if (generator_is_primitive()) return;
  }
  throw InternalError("no primitive polynomial found (impossible for a prime p)");
}

GaloisField::Element GaloisField::one() const {
  return constant(1);
}

GaloisField::Element GaloisField::constant(std::uint32_t c) const {
  Element element = zero();
  element[0] = c % prime_;
  return element;
}

GaloisField::Element GaloisField::generator() const {
  if (degree_ == 1) {
    // GF(p) itself: the modulus is x - g, so x reduces to the constant g = -c_0.
    return constant((prime_ - modulus_[0]) % prime_);
  }
  Element element = zero();
  element[1] = 1;
  return element;
}

bool GaloisField::is_zero(const Element& a) const {
  for (auto c : a)
    if (c != 0) return false;
  return true;
}

GaloisField::Element GaloisField::add(const Element& a, const Element& b) const {
  Element sum(degree_);
  for (std::uint32_t i = 0; i < degree_; ++i) sum[i] = (a[i] + b[i]) % prime_;
  return sum;
}

GaloisField::Element GaloisField::multiply(const Element& a, const Element& b) const {
  const std::uint64_t p = prime_;
  std::vector<std::uint64_t> product(2 * degree_ - 1, 0);
  for (std::uint32_t i = 0; i < degree_; ++i) {
    if (a[i] == 0) continue;
    for (std::uint32_t j = 0; j < degree_; ++j) product[i + j] = (product[i + j] + a[i] * b[j]) % p;
  }
  // Reduce from the top: x^m = -(c_0 + ... + c_{m-1} x^(m-1)).
  for (std::uint32_t top = 2 * degree_ - 2; top >= degree_; --top) {
    const std::uint64_t lead = product[top];
    if (lead != 0) {
      product[top] = 0;
      for (std::uint32_t i = 0; i < degree_; ++i) {
        const std::uint64_t term = lead * modulus_[i] % p;
        product[top - degree_ + i] = (product[top - degree_ + i] + p - term) % p;
      }
    }
    if (top == degree_) break;
  }
  Element result(degree_);
  for (std::uint32_t i = 0; i < degree_; ++i) result[i] = static_cast<std::uint32_t>(product[i]);
  return result;
}

GaloisField::Element GaloisField::multiply_by_generator(const Element& a) const {
  if (degree_ == 1) return multiply(a, generator());
  const std::uint64_t p = prime_;
  const std::uint64_t lead = a[degree_ - 1];
  Element shifted(degree_);
  shifted[0] = 0;
  for (std::uint32_t i = 1; i < degree_; ++i) shifted[i] = a[i - 1];
  for (std::uint32_t i = 0; i < degree_; ++i)
    shifted[i] = static_cast<std::uint32_t>((shifted[i] + p - lead * modulus_[i] % p) % p);
  return shifted;
}

GaloisField::Element GaloisField::power(Element base, std::uint64_t exponent) const {
  Element result = one();
  while (exponent > 0) {
    if (exponent & 1) result = multiply(result, base);
    exponent >>= 1;
    if (exponent > 0) base = multiply(base, base);
  }
  return result;
}

GaloisField::Element GaloisField::inverse(const Element& a) const {
  if (is_zero(a)) throw InternalError("GaloisField::inverse: zero has no inverse");
  return power(a, order_ - 2);  // a^(p^m - 2) = a^-1 in a field
}

bool GaloisField::generator_is_primitive() const {
  const std::uint64_t group_order = order_ - 1;
  // For m = 1 the modulus x - g encodes the candidate g directly (see generator()).
  const Element x = generator();
  if (degree_ == 1 && is_zero(x)) return false;
  if (power(x, group_order) != one()) return false;
  for (const auto& factor : factorize(group_order))
    if (power(x, group_order / factor.prime) == one()) return false;
  return true;
}

GaloisField::Element relative_trace(const GaloisField& field, const GaloisField::Element& a,
                                    std::uint32_t extension_degree) {
  if (extension_degree == 0 || field.degree() % extension_degree != 0)
    throw InternalError("relative_trace: extension degree must divide the field degree");
  const std::uint64_t q = integer_power(field.characteristic(), field.degree() / extension_degree);
  GaloisField::Element conjugate = a;
  GaloisField::Element sum = a;
  for (std::uint32_t i = 1; i < extension_degree; ++i) {
    conjugate = field.power(conjugate, q);
    sum = field.add(sum, conjugate);
  }
  return sum;
}

}  // namespace lwir::ura
