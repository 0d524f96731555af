// kirchhoff-sim's checkpoints (common/optics/imaging_matrix.h): the identity they must match,
// and what happens to one of another identity (kept aside, never replaced by fewer columns).
#include <catch2/catch.hpp>
#include <filesystem>

#include "common/io/hdf5_file.h"
#include "common/optics/imaging_matrix.h"
#include "test_helpers.h"

using namespace lwir;
using Catch::Matchers::Contains;

namespace {

optics::CheckpointPolicy policy_at(const std::filesystem::path& path, const std::string& code) {
  optics::CheckpointPolicy policy;
  policy.path = path.string();
  policy.identity = {{"config slice", std::string(64, 'c')}, {"code version", code}};
  return policy;
}

// A set of `total` directions of 3 cells, the first `done` finished.
optics::ColumnSet columns(std::size_t total, std::size_t done) {
  optics::ColumnSet set;
  set.cells = 3;
  for (std::size_t d = 0; d < total; ++d) set.directions.push_back(d);
  set.columns.assign(total * 3, 0.5f);
  set.done.assign(total, 0);
  for (std::size_t d = 0; d < done; ++d) set.done[d] = 1;
  return set;
}

std::size_t stored_done(const std::string& path) {
  std::size_t count = 0;
  for (auto flag : io::Hdf5File::open_read_only(path).read<std::uint8_t>("/done").data)
    count += flag;
  return count;
}

}  // namespace

TEST_CASE("a checkpoint's identity: its parts joined by spaces, each present", "[checkpoint]") {
  test::ScratchDirectory scratch("checkpoint-identity");
  auto policy = policy_at(scratch / ".F.h5.checkpoint.h5", "0.1.0+abc");
  CHECK(policy.identity_string() == std::string(64, 'c') + " 0.1.0+abc");
  CHECK(policy.stale_path() == (scratch / ".F.h5.checkpoint.stale.h5").string());
  policy.identity[1].value = "has space";
  CHECK_THROWS_WITH(policy.identity_string(), Contains("code version"));
  policy.identity[1].value = "";
  CHECK_THROWS(policy.identity_string());
  policy.identity.clear();
  CHECK_THROWS(policy.identity_string());
}

TEST_CASE("a checkpoint of another identity is kept aside, never replaced by fewer columns",
          "[checkpoint]") {
  test::ScratchDirectory scratch("checkpoint-stale");
  const auto path = scratch / ".F.h5.checkpoint.h5";
  const auto older = policy_at(path, "0.1.0+older"), newer = policy_at(path, "0.1.0+newer");
  optics::write_checkpoint(older, columns(8, 6));
  auto set = columns(8, 0);
  // The same identity resumes.
  CHECK(optics::restore_checkpoint(older, set) == 6);
  // Another code version: not resumed, moved aside whole.
  set = columns(8, 0);
  CHECK(optics::restore_checkpoint(newer, set) == 0);
  CHECK(set.done_count() == 0);
  CHECK_FALSE(std::filesystem::exists(path));
  REQUIRE(std::filesystem::exists(newer.stale_path()));
  CHECK(stored_done(newer.stale_path()) == 6);
  // The newer run leaves 2 columns and a third version starts: the 6 stay aside, the 2 go.
  optics::write_checkpoint(newer, columns(8, 2));
  const auto third = policy_at(path, "0.1.0+third");
  set = columns(8, 0);
  CHECK(optics::restore_checkpoint(third, set) == 0);
  CHECK_FALSE(std::filesystem::exists(path));
  CHECK(stored_done(third.stale_path()) == 6);
  // A mismatched checkpoint with more columns than the stale one replaces it.
  optics::write_checkpoint(newer, columns(8, 7));
  set = columns(8, 0);
  CHECK(optics::restore_checkpoint(third, set) == 0);
  CHECK(stored_done(third.stale_path()) == 7);
}
