// How long the staleness check of inputs read by path takes on a tree the size of all of KAIST
// (about 190,000 files: 95,328 frame pairs' images and annotations; issue 25): a generated tree
// of small files, its manifest noted once, then checked unchanged (sizes and times only), with
// one file rewritten (one hash), and with a file added (the listing differs). Prints each time
// and its ratio to the time of listing the tree alone, measured in the same run.
// usage: lwir-bench-input-files [FILES] [DIR]   (default 190000 files under a temporary folder)
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/io/input_files.h"

namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  const long files = argc > 1 ? std::stol(argv[1]) : 190000;
  const fs::path root =
      argc > 2 ? fs::path(argv[2])
               : fs::temp_directory_path() / fmt::format("lwir-bench-inputs-{}", files);
  fs::remove_all(root);
  auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < files; ++k) {
    const fs::path path =
        root / fmt::format("set{:02d}/V{:03d}/I{:05d}.txt", k % 12, (k / 12) % 20, k);
    if (k < 240) fs::create_directories(path.parent_path());
    std::ofstream(path) << "frame " << k << " " << std::string(200, 'x') << "\n";
  }
  fmt::print("generated {} files under {} in {:.1f} s\n", files, root.string(),
             seconds_since(start));

  start = std::chrono::steady_clock::now();
  std::size_t listed = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    listed += entry.is_regular_file();
  const double listing = seconds_since(start);
  fmt::print("baseline: listing the tree ({} files): {:.3f} s\n", listed, listing);

  start = std::chrono::steady_clock::now();
  lwir::io::note_input_path(root);
  const auto manifest = lwir::io::noted_input_files();
  const double noting = seconds_since(start);
  fmt::print("noting (listing + hashing every file, done once by the stage): {:.3f} s ({:.1f}x)\n",
             noting, noting / listing);

  const auto check = [&](const char* what) {
    const auto begin = std::chrono::steady_clock::now();
    const auto changes = lwir::io::input_file_changes(manifest);
    const double took = seconds_since(begin);
    fmt::print("check, {}: {:.3f} s ({:.1f}x the listing), {} change(s){}\n", what, took,
               took / listing, changes.size(), changes.empty() ? "" : ": " + changes.front());
  };
  check("nothing changed");
  std::ofstream(root / "set03/V004/I00051.txt") << "rewritten\n";
  check("one file rewritten");
  std::ofstream(root / "set03/V004/new.txt") << "added\n";
  check("one file added");
  fs::remove_all(root);
  return 0;
}
