// Inputs read by path as dependencies by content (common/io/input_files.h): what a later check
// reports after a file is changed, touched, removed, or a file is added to a listed folder.
#include <sys/stat.h>
#include <utime.h>

#include <catch2/catch.hpp>
#include <filesystem>

#include "common/io/input_files.h"
#include "test_helpers.h"

using namespace lwir;
using Catch::Matchers::Contains;

namespace {

// Sets the modification time of `path` to `seconds` after the epoch (a touch to a known time).
void set_mtime(const std::filesystem::path& path, long seconds) {
  const struct utimbuf times { seconds, seconds };
  REQUIRE(::utime(path.c_str(), &times) == 0);
}

}  // namespace

TEST_CASE("input files by content: changed, touched, removed and added files", "[input_files]") {
  test::ScratchDirectory scratch("input-files");
  const auto root = scratch / "frames";
  std::filesystem::create_directories(root / "day");
  test::write_text(root / "day/a.txt", "alpha");
  test::write_text(root / "day/b.txt", "bravo");
  io::note_input_tree(root);
  io::note_input_file(root / "day/a.txt");
  io::note_input_path(root / "day/b.txt");
  const auto manifest = io::noted_input_files();
  REQUIRE(manifest["files"].size() == 2);
  REQUIRE(manifest["trees"].size() == 1);
  CHECK(manifest["trees"][0][1] == 2);
  CHECK(io::input_file_changes(manifest).empty());

  // A touch that keeps the content is no change (the hash decides); the same size with another
  // content is.
  set_mtime(root / "day/a.txt", 1000000);
  CHECK(io::input_file_changes(manifest).empty());
  test::write_text(root / "day/a.txt", "ALPHA");
  set_mtime(root / "day/a.txt", 1000000);
  auto changes = io::input_file_changes(manifest);
  REQUIRE(changes.size() == 1);
  CHECK_THAT(changes[0], Contains("changed: ") && Contains("a.txt"));
  test::write_text(root / "day/a.txt", "alpha");
  CHECK(io::input_file_changes(manifest).empty());

  // A file added to the listed folder, or one removed.
  test::write_text(root / "day/c.txt", "charlie");
  changes = io::input_file_changes(manifest);
  REQUIRE(changes.size() == 1);
  CHECK_THAT(changes[0], Contains("files added or removed under") && Contains("3 files, were 2"));
  std::filesystem::remove(root / "day/c.txt");
  std::filesystem::remove(root / "day/b.txt");
  changes = io::input_file_changes(manifest);
  REQUIRE(changes.size() == 2);
  CHECK_THAT(changes[0], Contains("removed: ") && Contains("b.txt"));
  CHECK_THAT(changes[1], Contains("1 files, were 2"));
}
