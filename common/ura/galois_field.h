#pragma once
// The finite field GF(p^m) as polynomials over GF(p) modulo a primitive polynomial, so that the
// class x is a primitive element (it generates the multiplicative group of order p^m - 1).
// Sized for coded-aperture work: p^m < 2^62, elements as coefficient vectors.
#include <cstdint>
#include <vector>

namespace lwir::ura {

class GaloisField {
 public:
  // Coefficients of 1, x, ..., x^(m-1), each in [0, p).
  using Element = std::vector<std::uint32_t>;

  // Finds the lexicographically first primitive monic polynomial of degree m over GF(p).
  GaloisField(std::uint32_t prime, std::uint32_t degree);

  std::uint32_t characteristic() const { return prime_; }
  std::uint32_t degree() const { return degree_; }
  std::uint64_t order() const { return order_; }  // p^m
  // Monic modulus, coefficients of 1, x, ..., x^m.
  const std::vector<std::uint32_t>& modulus() const { return modulus_; }

  Element zero() const { return Element(degree_, 0); }
  Element one() const;
  Element generator() const;  // the class of x: primitive by construction
  // The element with integer image c (c mod p) in the prime subfield.
  Element constant(std::uint32_t c) const;

  Element add(const Element& a, const Element& b) const;
  Element multiply(const Element& a, const Element& b) const;
  Element multiply_by_generator(const Element& a) const;
  Element power(Element base, std::uint64_t exponent) const;
  Element inverse(const Element& a) const;  // throws for zero
  bool is_zero(const Element& a) const;

 private:
  bool generator_is_primitive() const;

  std::uint32_t prime_;
  std::uint32_t degree_;
  std::uint64_t order_;
  std::vector<std::uint32_t> modulus_;
};

// Relative trace Tr_{GF(q^e)/GF(q)}(a) = a + a^q + ... + a^(q^(e-1)), with GF(q^e) = field and
// q = p^(m/e). The result lies in the subfield GF(q).
GaloisField::Element relative_trace(const GaloisField& field, const GaloisField::Element& a,
                                    std::uint32_t extension_degree);

}  // namespace lwir::ura
