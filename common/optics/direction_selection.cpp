#include "common/optics/direction_selection.h"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "common/core/errors.h"

namespace lwir::optics {
namespace {

bool parse_integer(std::string_view text, long long& value) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r'))
    text.remove_suffix(1);
  if (text.empty()) return false;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

// "A:B" with 0 <= A < B <= limit.
std::pair<long long, long long> parse_range(const std::string& spec, std::string_view range,
                                            const char* axis, int limit) {
  const auto colon = range.find(':');
  long long first = 0, last = 0;
  if (colon == std::string_view::npos || !parse_integer(range.substr(0, colon), first) ||
      !parse_integer(range.substr(colon + 1), last))
    throw ConfigError(
        fmt::format("--directions '{}': '{}' is not a range {}0:{}1", spec, range, axis, axis));
  if (first < 0 || last > limit || first >= last)
    throw ConfigError(fmt::format(
        "--directions '{}': {} range {}:{} is empty or leaves the grid [0, {}) (half-open)", spec,
        axis, first, last, limit));
  return {first, last};
}

}  // namespace

std::vector<std::uint64_t> parse_direction_selection(const std::string& spec, int cells_x,
                                                     int cells_y) {
  const std::uint64_t n = std::uint64_t(cells_x) * std::uint64_t(cells_y);
  std::vector<std::uint64_t> directions;
  if (!spec.empty() && spec.front() == '@') {
    const std::string path = spec.substr(1);
    std::ifstream in(path);
    if (!in)
      throw ConfigError(fmt::format("--directions: cannot read '{}' ({}): {}", path,
                                    std::filesystem::absolute(path).string(),
                                    std::strerror(errno)));
    std::set<std::uint64_t> seen;
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      std::string_view text(line);
      if (const auto hash = text.find('#'); hash != std::string_view::npos)
        text = text.substr(0, hash);
      if (text.find_first_not_of(" \t\r") == std::string_view::npos) continue;
      long long value = 0;
      if (!parse_integer(text, value) || value < 0 || std::uint64_t(value) >= n)
        throw ConfigError(
            fmt::format("{}:{}: '{}' is not a direction index of the {}x{} grid (0 .. {})", path,
                        number, line, cells_x, cells_y, n - 1));
      if (!seen.insert(std::uint64_t(value)).second)
        throw ConfigError(fmt::format("{}:{}: direction {} is listed twice", path, number, value));
      directions.push_back(std::uint64_t(value));
    }
    if (directions.empty()) throw ConfigError(fmt::format("--directions: '{}' lists none", path));
    return directions;
  }
  const auto comma = spec.find(',');
  if (comma == std::string::npos)
    throw ConfigError(
        fmt::format("--directions '{}': expected IX0:IX1,IY0:IY1 (half-open) or @FILE", spec));
  const auto [x0, x1] = parse_range(spec, std::string_view(spec).substr(0, comma), "IX", cells_x);
  const auto [y0, y1] = parse_range(spec, std::string_view(spec).substr(comma + 1), "IY", cells_y);
  for (long long iy = y0; iy < y1; ++iy)
    for (long long ix = x0; ix < x1; ++ix)
      directions.push_back(std::uint64_t(iy) * std::uint64_t(cells_x) + std::uint64_t(ix));
  return directions;
}

}  // namespace lwir::optics
