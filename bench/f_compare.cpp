// Compares two imaging matrices: relative Frobenius difference and the worst column's relative
// difference, ||F_a - F_b|| / ||F_b||. Used by bench/convergence_study.sh.
//   lwir-f-compare a/F.h5 b/F.h5
#include <fmt/format.h>

#include <cmath>

#include "common/io/hdf5_file.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    fmt::print(stderr, "usage: lwir-f-compare A.h5 B.h5\n");
    return 2;
  }
  const auto a = lwir::io::Hdf5File::open_read_only(argv[1]).read<float>("/F");
  const auto b = lwir::io::Hdf5File::open_read_only(argv[2]).read<float>("/F");
  if (a.shape != b.shape) {
    fmt::print(stderr, "shapes differ\n");
    return 1;
  }
  const std::size_t rows = a.shape[0], columns = a.shape[1];
  double difference = 0, reference = 0, worst_column = 0;
  for (std::size_t j = 0; j < columns; ++j) {
    double column_difference = 0, column_reference = 0;
    for (std::size_t p = 0; p < rows; ++p) {
      const double d = double(a.data[p * columns + j]) - b.data[p * columns + j];
      column_difference += d * d;
      column_reference += double(b.data[p * columns + j]) * b.data[p * columns + j];
    }
    difference += column_difference;
    reference += column_reference;
    if (column_reference > 0)
      worst_column = std::max(worst_column, std::sqrt(column_difference / column_reference));
  }
  fmt::print("relative Frobenius difference {:.3e}, worst column {:.3e}\n",
             std::sqrt(difference / reference), worst_column);
  return 0;
}
