#include "common/kaist/bbgt.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/core/errors.h"

namespace lwir::kaist {

Box intersection(const Box& a, const Box& b) {
  const double left = std::max(a.left, b.left), top = std::max(a.top, b.top);
  const double right = std::min(a.right(), b.right()), bottom = std::min(a.bottom(), b.bottom());
  return {left, top, std::max(0.0, right - left), std::max(0.0, bottom - top)};
}

double parse_field_number(const std::string& token, const std::string& path, int line, int field) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(token, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != token.size() || !std::isfinite(value))
    throw RuntimeError(
        fmt::format("{}:{}: field {} '{}' is not a number", path, line, field, token));
  return value;
}

std::vector<BbgtObject> read_bbgt(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RuntimeError(fmt::format("{}: cannot read the annotation file", path));
  std::stringstream text;
  text << in.rdbuf();
  return parse_bbgt(text.str(), path);
}

std::vector<BbgtObject> parse_bbgt(const std::string& text, const std::string& path) {
  std::vector<BbgtObject> objects;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (line.rfind("%", 0) == 0) {
      if (number == 1 && line.find("bbGt") == std::string::npos)
        throw RuntimeError(fmt::format("{}:1: expected the header '% bbGt version=3'", path));
      continue;
    }
    std::istringstream fields(line);
    std::vector<std::string> tokens;
    for (std::string token; fields >> token;) tokens.push_back(token);
    if (tokens.size() < 12)
      throw RuntimeError(fmt::format(
          "{}:{}: expected a label and 11 numbers (left top width height occlusion vis_left "
          "vis_top vis_width vis_height ignore angle), got {} field(s): '{}'",
          path, number, tokens.size(), line));
    // The label is everything before the last 11 fields (it may contain a space).
    const std::size_t label_fields = tokens.size() - 11;
    BbgtObject object;
    for (std::size_t k = 0; k < label_fields; ++k) object.label += (k ? " " : "") + tokens[k];
    double values[11];
    for (int k = 0; k < 11; ++k)
      values[k] = parse_field_number(tokens[label_fields + std::size_t(k)], path, number,
                                     int(label_fields) + k + 1);
    object.box = {values[0], values[1], values[2], values[3]};
    object.occlusion = int(values[4]);
    object.visible = {values[5], values[6], values[7], values[8]};
    object.ignore = int(values[9]);
    object.angle = values[10];
    if (object.box.width < 0 || object.box.height < 0)
      throw RuntimeError(fmt::format("{}:{}: negative box size", path, number));
    objects.push_back(object);
  }
  return objects;
}

std::string format_bbgt(const std::vector<BbgtObject>& objects) {
  std::string text = "% bbGt version=3\n";
  const auto integer = [](double value) { return long(std::lround(value)); };
  for (const auto& o : objects)
    text +=
        fmt::format("{} {} {} {} {} {} {} {} {} {} {} {}\n", o.label, integer(o.box.left),
                    integer(o.box.top), integer(o.box.width), integer(o.box.height), o.occlusion,
                    integer(o.visible.left), integer(o.visible.top), integer(o.visible.width),
                    integer(o.visible.height), o.ignore, integer(o.angle));
  return text;
}

}  // namespace lwir::kaist
