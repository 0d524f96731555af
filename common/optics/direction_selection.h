#pragma once
// Which columns of F to compute (`kirchhoff-sim --directions SPEC`): a rectangle of the direction
// grid "IX0:IX1,IY0:IY1" (half-open, as shards are), or "@FILE" with one direction index
// j = iy * r + ix per line ('#' starts a comment). Directions come out in ascending j for a
// rectangle and in file order for a list; a list must not repeat one.
#include <cstdint>
#include <string>
#include <vector>

namespace lwir::optics {

// Throws ConfigError naming the spec (or file and line) and what is wrong.
std::vector<std::uint64_t> parse_direction_selection(const std::string& spec, int cells_x,
                                                     int cells_y);

}  // namespace lwir::optics
