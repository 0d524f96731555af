#include <catch2/catch.hpp>

#include "common/logging/progress.h"

using namespace lwir::logging;

TEST_CASE("durations format as s, m s and h m", "[progress]") {
  CHECK(format_duration(0) == "0s");
  CHECK(format_duration(44.6) == "45s");
  CHECK(format_duration(185) == "3m05s");
  CHECK(format_duration(7620) == "2h07m");
  CHECK(format_duration(-1) == "?");
}

TEST_CASE("the ETA extrapolates the mean rate", "[progress]") {
  CHECK(estimate_remaining_seconds(0, 100, 10) < 0);  // unknown yet
  CHECK(estimate_remaining_seconds(25, 100, 10) == Approx(30));
  CHECK(estimate_remaining_seconds(100, 100, 10) == 0);
}
