#pragma once
// KAIST / Caltech annotations in the Piotr toolbox's `% bbGt version=3` text format: one object
// per line, `label left top width height occlusion vis_left vis_top vis_width vis_height ignore
// angle` (pixels; occlusion 0 none, 1 partial, 2 heavy; ../shared/kaist-eval/README.md).
#include <string>
#include <vector>

namespace lwir::kaist {

struct Box {
  double left = 0, top = 0, width = 0, height = 0;
  double area() const { return width > 0 && height > 0 ? width * height : 0.0; }
  double right() const { return left + width; }
  double bottom() const { return top + height; }
};
Box intersection(const Box& a, const Box& b);

struct BbgtObject {
  std::string label;  // person, people, person?, cyclist (or our "occluded person")
  Box box;
  int occlusion = 0;
  Box visible;  // all zero when not annotated
  int ignore = 0;
  double angle = 0;
  bool has_visible_box() const { return visible.width > 0 && visible.height > 0; }
};

// One numeric field of a text line; throws RuntimeError "path:line: field N 'token' is not a
// number" (shared by the annotation and detection readers).
double parse_field_number(const std::string& token, const std::string& path, int line, int field);

// Throws RuntimeError "path:line: what" for a malformed line or a wrong header.
std::vector<BbgtObject> read_bbgt(const std::string& path);
std::vector<BbgtObject> parse_bbgt(const std::string& text, const std::string& path);
// Labels with spaces ("occluded person") are written with the space, as KAIST-style tools split
// on the last 11 fields.
std::string format_bbgt(const std::vector<BbgtObject>& objects);

}  // namespace lwir::kaist
