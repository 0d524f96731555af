// lwir-test-dataset-sha256 FILE DATASET: the SHA-256 of one HDF5 dataset's bytes, for the shell
// tests that compare artifacts made by different routes (tests/cluster).
#include <cstdio>
#include <exception>

#include "common/core/sha256.h"
#include "common/io/hdf5_file.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s FILE DATASET\n", argv[0]);
    return 2;
  }
  try {
    const auto file = lwir::io::Hdf5File::open_read_only(argv[1]);
    const auto bytes = file.read_bytes(argv[2]);
    lwir::Sha256 hash;
    hash.update(bytes.data(), bytes.size());
    std::printf("%s\n", hash.hex_digest().c_str());
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s\n", argv[0], error.what());
    return 1;
  }
}
