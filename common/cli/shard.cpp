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

}  // namespace lwir::cli
