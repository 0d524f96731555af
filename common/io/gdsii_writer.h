#pragma once
// A minimal GDSII stream writer (the photomask format: big-endian records, excess-64 reals):
// one library, one structure, BOUNDARY elements on one layer. Written atomically.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lwir::io {

struct GdsRectangle {
  std::int32_t x0, y0, x1, y1;  // database units
};

struct GdsLayout {
  std::string library_name = "LWIR";
  std::string structure_name = "MASK";
  double database_unit_m = 1e-9;        // one database unit in metres
  double user_unit_in_database = 1e-3;  // user unit (um) = 1000 database units
  int layer = 1;
  std::vector<GdsRectangle> rectangles;
};

void write_gdsii(const std::string& path, const GdsLayout& layout);
// GDSII 8-byte real (excess-64, base 16) encoding, exposed for tests.
std::array<unsigned char, 8> gdsii_real8(double value);

// Open pixels of a binary raster [height][width] as rectangles: runs of each row, merged with
// identical runs of the rows below. Coordinates in pixels.
std::vector<GdsRectangle> raster_rectangles(const std::vector<std::uint8_t>& raster, int width,
                                            int height);

}  // namespace lwir::io
