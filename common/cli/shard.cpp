#include "common/cli/shard.h"

#include <fmt/format.h>

#include <sstream>

#include "common/core/errors.h"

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

}  // namespace lwir::cli
