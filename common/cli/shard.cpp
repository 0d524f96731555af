#include "common/cli/shard.h"

#include <fmt/format.h>

#include <iostream>
#include <sstream>

#include "common/core/errors.h"
#include "common/logging/log.h"

namespace lwir::cli {

Shard parse_shard(const std::string& text) {
  Shard shard;
  if (text.empty()) return shard;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> shard.index >> slash >> shard.count) || slash != '/' || shard.count < 1 ||
      shard.index < 0 || shard.index >= shard.count || !in.eof())
    throw ConfigError(fmt::format("--shard: '{}' is not I/N with 0 <= I < N", text));
  return shard;
}

int parse_shard_count(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  int count = 0;
  try {
    count = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || count < 1)
    throw ConfigError(fmt::format("--{}: '{}' is not a shard count", option, text));
  return count;
}

std::vector<UnusableShard> shards_missing_columns(const std::vector<std::size_t>& missing,
                                                  const std::string& where) {
  std::vector<UnusableShard> shards;
  for (std::size_t index = 0; index < missing.size(); ++index)
    if (missing[index] > 0)
      shards.push_back({int(index), fmt::format("{} columns not in {}", missing[index], where)});
  return shards;
}

std::string shard_indices(const std::vector<UnusableShard>& shards) {
  std::string indices;
  for (const auto& shard : shards) {
    if (!indices.empty()) indices += ' ';
    indices += std::to_string(shard.index);
  }
  return indices;
}

void print_unusable_shards(const std::vector<UnusableShard>& shards, int count) {
  for (const auto& shard : shards)
    logging::log_info("shard {}/{}: {}", shard.index, count, shard.reason);
  logging::log_info("{} of {} shards usable", count - int(shards.size()), count);
  std::cout << shard_indices(shards) << std::endl;
}

}  // namespace lwir::cli
