#pragma once
// Work split over processes or machines: `--shard I/N` takes the items k with k mod N = I.
#include <cstdint>
#include <string>

namespace lwir::cli {

struct Shard {
  int index = 0, count = 1;
  bool owns(std::uint64_t item) const {
    return item % std::uint64_t(count) == std::uint64_t(index);
  }
};

// Parses "I/N" (0 <= I < N); "" is the whole job, 0/1. Throws ConfigError naming the option.
Shard parse_shard(const std::string& text);
// Parses the N of `--<option> N` (a positive integer). Throws ConfigError naming the option.
int parse_shard_count(const std::string& option, const std::string& text);

}  // namespace lwir::cli
