#pragma once
// Work split over processes or machines: `--shard I/N` takes the items k with k mod N = I.
#include <cstdint>
#include <string>
#include <vector>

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

// A shard that `--check-shards N` finds a merge or a scoring run could not use, and why.
struct UnusableShard {
  int index;
  std::string reason;
};
// From per-shard counts of columns not yet in a column cache (`where`: "the cache", ...).
std::vector<UnusableShard> shards_missing_columns(const std::vector<std::size_t>& missing,
                                                  const std::string& where);
// "1 4": the indices, space-separated.
std::string shard_indices(const std::vector<UnusableShard>& shards);
// The answer of --check-shards: each reason logged as "shard I/N: ...", then the indices on one
// stdout line (what pipelines/slurm_array.sh reads).
void print_unusable_shards(const std::vector<UnusableShard>& shards, int count);

}  // namespace lwir::cli
