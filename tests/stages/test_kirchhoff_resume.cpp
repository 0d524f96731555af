// lwir-kirchhoff-sim interrupted and resumed: kill -9 and the same F bit for bit, shards, damaged
// and foreign checkpoints, another camera's FFT wisdom.
#include <catch2/catch.hpp>

#include "kirchhoff_test_run.h"

using namespace lwir;
using namespace lwir::test::kirchhoff;
using Catch::Matchers::Contains;

TEST_CASE("lwir-kirchhoff-sim: kill -9, resume, and the same F bit for bit", "[kirchhoff]") {
  TinyRun reference;
  reference.prepare(48, 120);
  REQUIRE(test::run_command(reference.command("kirchhoff-sim", "--threads 2")).exit_code == 0);
  const auto expected = reference.matrix();

  TinyRun interrupted;
  interrupted.prepare(48, 0);  // a checkpoint after every column
  // The same measured FFT plans as the reference run (a run's wisdom, docs/simulation.md).
  std::filesystem::copy(reference.artifacts / "fftw_wisdom", interrupted.artifacts / "fftw_wisdom");
  const auto checkpoint = interrupted.artifacts / ".F.h5.checkpoint.h5";
  kill_after_first_checkpoint(interrupted);
  REQUIRE(std::filesystem::exists(checkpoint));
  REQUIRE_FALSE(std::filesystem::exists(interrupted.artifacts / "F.h5"));

  const auto resumed = test::run_command(interrupted.command("kirchhoff-sim", "--threads 2"));
  REQUIRE(resumed.exit_code == 0);
  CHECK_THAT(resumed.output, Contains("resuming:"));
  CHECK(interrupted.matrix() == expected);
  CHECK_FALSE(std::filesystem::exists(checkpoint));

  SECTION("shards and merge give the same F") {
    for (int shard = 0; shard < 3; ++shard)
      REQUIRE(
          test::run_command(reference.command("kirchhoff-sim", fmt::format("--shard {}/3", shard)))
              .exit_code == 0);
    std::filesystem::remove(reference.artifacts / "F.h5");
    const auto merged = test::run_command(reference.command("kirchhoff-sim", "--merge 3"));
    REQUIRE(merged.exit_code == 0);
    CHECK(reference.matrix() == expected);
    // A missing shard is an error that names it.
    std::filesystem::remove(reference.artifacts / "F.shard-1-of-3.h5");
    const auto incomplete = test::run_command(reference.command("kirchhoff-sim", "--merge 3"));
    CHECK(incomplete.exit_code == 1);
    CHECK_THAT(incomplete.output, Contains("F.shard-1-of-3.h5"));
    CHECK_THAT(incomplete.output, Contains("1 of 3 shards unusable (indices 1)"));
    // --check-shards names what a merge could not use: a missing shard and one that holds
    // another shard's directions (as a copy under the wrong name would).
    std::filesystem::copy_file(reference.artifacts / "F.shard-0-of-3.h5",
                               reference.artifacts / "F.shard-2-of-3.h5",
                               std::filesystem::copy_options::overwrite_existing);
    const auto check = test::run_command(reference.command("kirchhoff-sim", "--check-shards 3"));
    CHECK(check.exit_code == 0);
    CHECK_THAT(check.output, Contains("shard 1/3: ") && Contains("missing"));
    CHECK_THAT(check.output, Contains("shard 2/3: ") && Contains("directions, not the"));
    CHECK_THAT(check.output, Contains("1 of 3 shards usable"));
    CHECK(test::run_command(reference.command("kirchhoff-sim", "--check-shards 3x")).exit_code ==
          2);
    CHECK(test::run_command(reference.command("kirchhoff-sim", "--shard 3/3")).exit_code == 2);
  }
}

TEST_CASE("lwir-kirchhoff-sim: a damaged checkpoint is discarded, never resumed", "[kirchhoff]") {
  const InterruptedRun run(24);
  const auto& interrupted = run.interrupted;
  const auto& expected = run.expected;
  const auto& checkpoint = run.checkpoint;
  // One stored value of a finished column changed, the file otherwise as written (its identity
  // and recorded data hash kept): as a flipped bit on disk would leave it.
  {
    auto stored = StoredCheckpoint::read(checkpoint);
    const auto first_done =
        std::find(stored.done.begin(), stored.done.end(), 1) - stored.done.begin();
    REQUIRE(first_done < std::ptrdiff_t(stored.done.size()));
    stored.columns.data[std::size_t(first_done) * stored.columns.shape[1] + 3] *= 1e-20f;
    stored.write(checkpoint);
  }
  const auto resumed = test::run_command(interrupted.command("kirchhoff-sim", "--threads 2"));
  INFO(resumed.output);
  REQUIRE(resumed.exit_code == 0);
  CHECK_THAT(resumed.output, Contains("damaged checkpoint") && Contains("computed again"));
  CHECK_THAT(resumed.output, !Contains("resuming:"));
  CHECK(interrupted.matrix() == expected);
}

TEST_CASE("lwir-kirchhoff-sim: a checkpoint of another code version is named and kept aside",
          "[kirchhoff]") {
  const InterruptedRun run(24);
  const auto& interrupted = run.interrupted;
  const auto& expected = run.expected;
  const auto& checkpoint = run.checkpoint;
  const auto stale = (interrupted.artifacts / ".F.h5.checkpoint.stale.h5").string();
  const auto identity_of = [](const std::string& path) {
    return io::Hdf5File::open_read_only(path).string_attribute("/", "identity");
  };
  // The identity's parts: config slice, mask, code version, FFT wisdom (space-separated).
  const std::string current = identity_of(checkpoint);
  std::vector<std::string> parts;
  for (std::size_t start = 0; start <= current.size();) {
    const std::size_t end = std::min(current.find(' ', start), current.size());
    parts.push_back(current.substr(start, end - start));
    start = end + 1;
  }
  REQUIRE(parts.size() == 4);
  const std::string older = parts[0] + " " + parts[1] + " 0.0.0+older " + parts[3];
  {
    // The same columns, as an older build of the code would have left them.
    auto stored = StoredCheckpoint::read(checkpoint);
    stored.identity = older;
    stored.write(checkpoint);
  }
  // A run of this build names what differs, starts afresh and keeps the older checkpoint aside:
  // its own first checkpoint does not overwrite it.
  const auto output = kill_after_first_checkpoint(interrupted);
  CHECK_THAT(output, Contains("code version 0.0.0+older (this run: " + parts[2] + ")"));
  CHECK_THAT(output, Contains("kept as " + stale));
  CHECK_THAT(output, !Contains("resuming:"));
  REQUIRE(std::filesystem::exists(stale));
  CHECK(identity_of(stale) == older);
  CHECK(identity_of(checkpoint) == current);
  // Completed, the run leaves F and neither checkpoint.
  const auto resumed = test::run_command(interrupted.command("kirchhoff-sim", "--threads 2"));
  INFO(resumed.output);
  REQUIRE(resumed.exit_code == 0);
  CHECK_THAT(resumed.output, Contains("resuming:"));
  CHECK(interrupted.matrix() == expected);
  CHECK_FALSE(std::filesystem::exists(checkpoint));
  CHECK_FALSE(std::filesystem::exists(stale));
}

TEST_CASE("lwir-kirchhoff-sim: another camera's FFT wisdom is replaced, never used",
          "[kirchhoff]") {
  TinyRun other, run;
  other.prepare(2, 120);
  REQUIRE(test::run_command(other.command("kirchhoff-sim")).exit_code == 0);
  run.prepare(3, 120);
  REQUIRE(test::run_command(run.command("kirchhoff-sim")).exit_code == 0);
  const auto wisdom_of = [](const TinyRun& tiny) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(tiny.artifacts / "fftw_wisdom"))
      if (entry.path().extension() == ".wisdom") files.push_back(entry.path());
    REQUIRE(files.size() == 1);
    return files.front();
  };
  const auto own = wisdom_of(run);
  const auto read_text = [](const std::filesystem::path& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  CHECK_THAT(read_text(own), Contains("lwir-fft-wisdom 1 "));
  // The smaller camera's file under this camera's name, as a copy by hand would leave it.
  std::filesystem::copy_file(wisdom_of(other), own,
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::remove(run.artifacts / "F.h5");
  const auto rerun = test::run_command(run.command("kirchhoff-sim"));
  INFO(rerun.output);
  REQUIRE(rerun.exit_code == 0);
  CHECK_THAT(rerun.output, Contains("not this camera's FFT wisdom"));
  CHECK(read_text(own) != read_text(wisdom_of(other)));
  const auto full = run.matrix();
  const auto wisdom_sha = io::Hdf5File::open_read_only((run.artifacts / "F.h5").string())
                              .string_attribute("/", "fft_wisdom_sha256");
  // Every later process imports the replaced file: the same columns, bit for bit, each time.
  for (int attempt = 0; attempt < 2; ++attempt) {
    std::filesystem::remove_all(run.artifacts / "column_cache");
    const auto output = run.scratch / "columns.h5";
    const auto result = test::run_command(
        run.command("kirchhoff-sim", "--directions 0:7,0:3 --output " + output.string()));
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    CHECK_THAT(result.output, !Contains("FFT wisdom"));
    const auto file = io::Hdf5File::open_read_only(output.string());
    CHECK(file.string_attribute("/", "fft_wisdom_sha256") == wisdom_sha);
    CHECK(file.read<float>("/F").data == full);
  }
}
