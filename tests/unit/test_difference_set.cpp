#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <set>

#include "common/core/errors.h"
#include "common/ura/difference_set.h"
#include "common/ura/number_theory.h"

using namespace lwir::ura;

namespace {

// Independent of difference_counts(): every ordered pair's difference, tallied in a map.
bool is_planar_difference_set(std::uint64_t v, const std::vector<std::uint64_t>& elements) {
  std::map<std::uint64_t, int> tally;
  for (auto a : elements)
    for (auto b : elements)
      if (a != b) ++tally[(a + v - b) % v];
  if (tally.size() != v - 1 || tally.count(0)) return false;
  return std::all_of(tally.begin(), tally.end(),
                     [](const auto& entry) { return entry.second == 1; });
}

// D is equivalent to E when E = t*D + s (mod v) for a multiplier t coprime to v and a shift s.
bool equivalent(std::uint64_t v, const std::vector<std::uint64_t>& d,
                const std::vector<std::uint64_t>& e) {
  const std::set<std::uint64_t> target(e.begin(), e.end());
  for (std::uint64_t t = 1; t < v; ++t) {
    if (gcd(t, v) != 1) continue;
    for (std::uint64_t s = 0; s < v; ++s) {
      std::set<std::uint64_t> image;
      for (auto x : d) image.insert((t * x + s) % v);
      if (image == target) return true;
    }
  }
  return false;
}

}  // namespace

TEST_CASE("Singer sets are (q^2+q+1, q+1, 1) difference sets", "[singer]") {
  for (std::uint64_t q : {2, 3, 4, 5, 7, 8, 9, 11, 13, 16, 25, 27, 32, 49, 64, 81, 107, 121, 125}) {
    INFO("q = " << q);
    const auto set = singer_difference_set(q);
    CHECK(set.v == q * q + q + 1);
    CHECK(set.k == q + 1);
    CHECK(set.lambda == 1);
    CHECK(set.elements.size() == q + 1);
    CHECK(std::is_sorted(set.elements.begin(), set.elements.end()));
    CHECK(is_planar_difference_set(set.v, set.elements));
    CHECK(has_difference_property(set));
  }
}

TEST_CASE("Singer sets match the known small planar difference sets", "[singer]") {
  // Physics notes section 1, up to translation and multipliers.
  CHECK(equivalent(7, singer_difference_set(2).elements, {0, 1, 3}));
  CHECK(equivalent(13, singer_difference_set(3).elements, {0, 1, 3, 9}));
  CHECK(equivalent(21, singer_difference_set(4).elements, {0, 1, 4, 14, 16}));
}

TEST_CASE("the paper's q = 107 set has 108 elements modulo 11557", "[singer]") {
  const auto set = singer_difference_set(107);
  CHECK(set.v == 11557);
  CHECK(set.k == 108);
  const auto counts = difference_counts(set.v, set.elements);
  CHECK(counts[0] == 0);
  CHECK(std::count(counts.begin() + 1, counts.end(), 1u) == 11556);
}

TEST_CASE("the property check rejects a set that is not a difference set", "[singer]") {
  DifferenceSet broken = singer_difference_set(5);
  broken.elements[0] = (broken.elements[0] + 1) % broken.v;
  CHECK_FALSE(has_difference_property(broken));
  CHECK_THROWS_AS(singer_difference_set(6), lwir::InternalError);
}
