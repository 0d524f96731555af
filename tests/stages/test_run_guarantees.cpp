// The promises of docs/pipeline.md "Guarantees", tried against the stage binaries on the tiny
// camera: inputs from different versions of a common ancestor are refused; one stage at a time
// per run directory; a full, read-only or impossible output directory fails before or during
// the write with the path and the system's reason and leaves nothing behind; a camera too large
// for this machine is refused before any work; kill -9 never damages the old artifact.
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <fstream>
#include <future>
#include <thread>

#include "common/core/sha256.h"
#include "common/io/artifact.h"
#include "common/io/hdf5_file.h"
#include "test_helpers.h"

using namespace lwir;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

struct TinyRun {
  test::ScratchDirectory scratch{"guarantees"};
  fs::path config = scratch / "tiny.json";
  fs::path artifacts = scratch / "artifacts";

  explicit TinyRun(const nlohmann::json& patch = nlohmann::json::object()) { write_config(patch); }
  void write_config(const nlohmann::json& patch) const {
    auto tiny = test::tiny_camera_config();
    tiny["sensor_sim"] =
        test::json_members(R"("test_scenes": 4, "kaist_root": "", "flat_frames": 2)");
    tiny["flat_field"] = test::json_members(R"("cold_level": 1, "hot_level": 10)");
    tiny["reconstruct"] = test::json_members(R"("input_kind": "raw")");
    tiny.merge_patch(patch);
    test::write_text(config, tiny.dump(2));
  }
  std::string command(const std::string& stage, const fs::path& directory,
                      const std::string& extra = "") const {
    return test::stage_binary(stage) + " --config " + config.string() + " --artifacts " +
           directory.string() + " " + extra;
  }
  test::CommandResult run(const std::string& stage, const std::string& extra = "") const {
    return test::run_command(command(stage, artifacts, extra));
  }
  void run_ok(std::initializer_list<const char*> stages) const {
    for (const char* stage : stages) {
      const auto result = run(stage);
      INFO(stage << ": " << result.output);
      REQUIRE(result.exit_code == 0);
    }
  }
};

std::string file_hash(const fs::path& path) {
  return sha256_file_hex(path.string());
}

// Names in `directory` that a failed or killed writer could leave: temporaries and probes.
std::vector<std::string> leftovers(const fs::path& directory) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp-") != std::string::npos || name.find(".write-probe") != std::string::npos)
      names.push_back(name);
  }
  return names;
}

// A tmpfs of `megabytes` at `where`, unmounted when the object dies.
class Tmpfs {
 public:
  Tmpfs(const fs::path& where, int megabytes, bool read_only = false) : where_(where) {
    fs::create_directories(where);
    mounted_ = test::run_command(fmt::format("mount -t tmpfs -o size={}m{} tmpfs {}", megabytes,
                                             read_only ? ",ro" : "", where.string()))
                   .exit_code == 0;
  }
  ~Tmpfs() {
    if (mounted_) test::run_command("umount " + where_.string());
  }
  bool mounted() const { return mounted_; }

 private:
  fs::path where_;
  bool mounted_ = false;
};

// Fills the file system of `directory` up to `leave_bytes` free.
void fill_leaving(const fs::path& directory, std::uint64_t leave_bytes) {
  fs::remove(directory / "filler");
  const auto available = fs::space(directory).available;
  REQUIRE(available > leave_bytes);
  test::run_command(fmt::format("head -c {} /dev/zero > {}", available - leave_bytes,
                                (directory / "filler").string()));
}

}  // namespace

TEST_CASE("lineage: a stage refuses inputs made from different versions of a common ancestor",
          "[guarantees]") {
  TinyRun run;
  run.run_ok({"ura", "fzp-mask", "kirchhoff-sim", "tikhonov", "bfgs-fit", "sensor-sim"});
  REQUIRE(run.run("reconstruct").exit_code == 0);
  // Every artifact lists the data hash of everything upstream of it.
  const auto lineage =
      nlohmann::json::parse(io::Hdf5File::open_read_only((run.artifacts / "ustar.h5").string())
                                .string_attribute("/", "lineage"));
  for (const char* ancestor : {"ura", "fzp-mask", "kirchhoff-sim", "tikhonov"})
    CHECK(lineage.contains(ancestor));
  CHECK(lineage["kirchhoff-sim"] == io::Hdf5File::open_read_only((run.artifacts / "F.h5").string())
                                        .string_attribute("/", "data_sha256"));

  // A new F (its slice changed), but only kirchhoff-sim rerun: Fstar.h5 still comes from the
  // old F, and its own slice (tikhonov, noise) did not change, so only the lineage can tell.
  run.write_config(nlohmann::json::parse(R"({"simulation": {"gap_change_um": 50}})"));
  run.run_ok({"kirchhoff-sim"});
  const auto ustar_before = file_hash(run.artifacts / "ustar.h5");
  auto result = run.run("bfgs-fit");
  INFO(result.output);
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("inputs from different versions of F.h5") &&
                                Contains("Fstar.h5") && Contains("F.h5") &&
                                Contains("Fstar.h5 is the stale one: rerun stage tikhonov"));
  CHECK(file_hash(run.artifacts / "ustar.h5") == ustar_before);

  // Bring U* up to date but not the sensor images: reconstruct must not decode images simulated
  // through the old F with the new decoder.
  run.run_ok({"tikhonov", "bfgs-fit"});
  result = run.run("reconstruct");
  INFO(result.output);
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("sensor.h5 is the stale one: rerun stage sensor-sim"));
  run.run_ok({"sensor-sim", "reconstruct"});
}

TEST_CASE("every stage validates the whole config: a gap change that leaves no gap",
          "[guarantees]") {
  TinyRun run(nlohmann::json::parse(R"({"simulation": {"gap_change_um": -1000}})"));
  for (const char* stage : {"ura", "tikhonov", "bfgs-fit", "reconstruct"}) {
    const auto result = run.run(stage);
    INFO(stage << ": " << result.output);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output,
               Contains("tiny.json: simulation.gap_change_um: -1000 um leaves no gap"));
  }
  run.write_config(nlohmann::json::parse(
      R"({"simulation": {"gap_change_um": 0}, "misalignment": {"gap_changes_um": [0, -400]}})"));
  const auto result = run.run("ura");
  CHECK(result.exit_code == 2);
  CHECK_THAT(result.output, Contains("misalignment.gap_changes_um: -400 um leaves no gap"));
  CHECK_FALSE(fs::exists(run.artifacts / "ura.h5"));
}

TEST_CASE("one stage at a time per run directory: wait, or refuse with --no-wait", "[guarantees]") {
  TinyRun run;
  fs::create_directories(run.artifacts);
  const auto lock = (run.artifacts / ".lock").string();
  // Another holder of the lock (as a second make's stage would be), until the test releases it
  // by removing `release`: every check below sees the lock in the state it needs.
  const auto release = run.scratch / "release";
  const auto locked = run.scratch / "locked";
  test::write_text(release, "");
  test::BackgroundCommand holder(
      fmt::format("flock {} sh -c 'touch {}; while [ -e {} ]; do sleep 0.05; done'", lock,
                  locked.string(), release.string()));
  REQUIRE(test::wait_until([&] { return fs::exists(locked); }));
  auto result = run.run("ura", "--no-wait");
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("is locked by") && Contains("--no-wait: not waiting"));
  CHECK_FALSE(fs::exists(run.artifacts / "ura.h5"));
  // A stage without --no-wait says that it waits, and runs once the holder lets go.
  test::BackgroundCommand waiter(run.command("ura", run.artifacts));
  const bool waiting = test::wait_until(
      [&] { return waiter.output().find("waiting for it to finish") != std::string::npos; });
  CHECK(waiting);
  CHECK_FALSE(fs::exists(run.artifacts / "ura.h5"));
  fs::remove(release);
  result = waiter.finish();
  INFO(result.output);
  CHECK(result.exit_code == 0);
  CHECK(fs::exists(run.artifacts / "ura.h5"));
  CHECK(holder.finish().exit_code == 0);
  // Shards share the lock: two shards of kirchhoff-sim at once both finish.
  run.run_ok({"fzp-mask"});
  auto first =
      std::async(std::launch::async, [&] { return run.run("kirchhoff-sim", "--shard 0/2"); });
  const auto second = run.run("kirchhoff-sim", "--shard 1/2");
  CHECK(second.exit_code == 0);
  CHECK(first.get().exit_code == 0);
}

TEST_CASE("a camera too large for this machine is refused before any work, with the estimate",
          "[guarantees]") {
  // q = 283: 80,373 cells, an F of 26 GB and an SVD of hundreds of GB.
  TinyRun run(nlohmann::json::parse(
      R"({"ura": {"q": 283, "width": null, "height": null},
          "geometry": {"sensor_width_px": 1200, "sensor_height_px": 700,
                       "mask_distance_um": 12000}})"));
  for (const char* stage : {"ura", "kirchhoff-sim", "tikhonov"}) {
    const auto result = run.run(stage);
    INFO(stage << ": " << result.output);
    CHECK(result.exit_code == 1);
    CHECK_THAT(result.output, Contains("tiny.json: the camera of 367 x 219 cells") &&
                                  Contains("GiB of memory") && Contains("--force to run anyway"));
  }
  CHECK_THAT(run.run("kirchhoff-sim").output, Contains("80373 x 80373 F"));
  CHECK_FALSE(fs::exists(run.artifacts / "ura.h5"));
  // The paper camera fits this class of machine, and the estimate is printed.
  const auto paper = test::run_command(test::stage_binary("tikhonov") + " --config " +
                                       std::string(LWIR_SOURCE_DIR) + "/configs/paper.json" +
                                       " --artifacts " + (run.scratch / "paper").string());
  CHECK_THAT(paper.output,
             Contains("estimated peak memory") && Contains("SVD of the 11557 x 11557 F"));
  // A lens camera is sized by its lens raster, not by the mosaic: a 100 mm clear aperture at
  // 0.25 um is 1.6e11 pixels, 1.5 TB, more than any machine this runs on (at 1 um, 93 GiB, was
  // estimated at 0.20 GiB before session 16, then out of memory).
  std::ifstream lens_in(std::string(LWIR_SOURCE_DIR) + "/configs/studies/lens.json");
  auto lens = nlohmann::json::parse(lens_in);
  lens["mask"]["lens"]["clear_aperture_um"] = 100000;
  lens["geometry"]["raster_pitch_um"] = 0.25;
  const auto lens_config = run.scratch / "huge-lens.json";
  test::write_text(lens_config, lens.dump(2));
  // ura warns (a camera of one aperture refuses only its own stages), fzp-mask refuses.
  const auto lens_stage = [&](const std::string& stage) {
    return test::run_command(test::stage_binary(stage) + " --config " + lens_config.string() +
                             " --artifacts " + (run.scratch / "huge-lens").string());
  };
  CHECK_THAT(lens_stage("ura").output, Contains("fzp-mask needs about"));
  const auto huge = lens_stage("fzp-mask");
  INFO(huge.output);
  CHECK(huge.exit_code == 1);
  CHECK_THAT(huge.output, Contains("lens raster (clear aperture)") && Contains("GiB of memory"));
  CHECK_FALSE(fs::exists(run.scratch / "huge-lens" / "mask.h5"));
}

TEST_CASE("a full disk: exit 1 with the path and the reason, no crash, nothing left behind",
          "[guarantees]") {
  if (!test::can_mount_tmpfs()) {
    LWIR_SKIP("needs root to mount a 20 MB tmpfs");
    return;
  }
  TinyRun run;
  run.run_ok({"ura", "fzp-mask", "kirchhoff-sim"});
  const fs::path full = run.scratch / "full";
  Tmpfs tmpfs(full, 20);
  REQUIRE(tmpfs.mounted());
  for (const char* file : {"ura.h5", "mask.h5", "F.h5", "fftw_wisdom"})
    fs::copy(run.artifacts / file, full / file, fs::copy_options::recursive);

  // sensor-sim: its output size is not known in advance, so the write itself fails.
  fill_leaving(full, 64 << 10);
  auto result = test::run_command(run.command("sensor-sim", full));
  INFO(result.output);
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("sensor.h5") && Contains("No space left on device"));
  CHECK_FALSE(fs::exists(full / "sensor.h5"));
  CHECK(leftovers(full).empty());

  // kirchhoff-sim: the PSF previews would come only with a new F.
  fs::remove(full / "F.h5");
  fill_leaving(full, 20 << 10);
  result = test::run_command(run.command("kirchhoff-sim", full));
  INFO(result.output);
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("F.h5") && Contains("No space left on device"));
  CHECK_FALSE(fs::exists(full / "F.h5"));
  CHECK_FALSE(fs::exists(full / "psf_0deg.png"));
  CHECK(leftovers(full).empty());
}

TEST_CASE("a read-only or impossible run directory fails before any work", "[guarantees]") {
  TinyRun run;
  run.run_ok({"ura"});
  // A path below a regular file cannot become a directory.
  auto result = test::run_command(run.command("fzp-mask", run.artifacts / "ura.h5" / "run"));
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("ura.h5/run: cannot create the run directory"));
  if (!test::can_mount_tmpfs()) {
    LWIR_SKIP("needs root to mount a read-only tmpfs");
    return;
  }
  const fs::path read_only = run.scratch / "read-only";
  Tmpfs tmpfs(read_only, 1, /*read_only=*/true);
  REQUIRE(tmpfs.mounted());
  result = test::run_command(run.command("ura", read_only));
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("read-only: not writable: Read-only file system"));
}

TEST_CASE("a read-only column cache is an error that names it, not an HDF5 dump", "[guarantees]") {
  if (!test::can_mount_tmpfs()) {
    LWIR_SKIP("needs root to mount a read-only tmpfs");
    return;
  }
  TinyRun run;
  run.run_ok({"ura", "fzp-mask"});
  Tmpfs cache(run.artifacts / "column_cache", 1, /*read_only=*/true);
  REQUIRE(cache.mounted());
  // Two threads: the cache entries are written from the simulation's worker threads.
  const auto result = test::run_command(run.command(
      "kirchhoff-sim", run.artifacts,
      "--threads 2 --directions 0:7,0:3 --output " + (run.scratch / "columns.h5").string()));
  INFO(result.output);
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("column_cache") && Contains("Read-only file system"));
  CHECK_THAT(result.output, !Contains("HDF5-DIAG"));
}

TEST_CASE("kill -9 during tikhonov or bfgs-fit keeps the old artifact, and a rerun completes",
          "[guarantees]") {
  TinyRun run(nlohmann::json::parse(R"({"ustar": {"max_iterations": 2000}})"));
  run.run_ok({"ura", "fzp-mask", "kirchhoff-sim", "tikhonov", "bfgs-fit"});
  for (const auto& [stage, artifact] :
       {std::pair{"tikhonov", "Fstar.h5"}, std::pair{"bfgs-fit", "ustar.h5"}}) {
    // How long an uninterrupted run takes, then kills at 20 %, 50 % and 80 % of it.
    const auto start = std::chrono::steady_clock::now();
    REQUIRE(run.run(stage).exit_code == 0);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (double fraction : {0.2, 0.5, 0.8}) {
      INFO(stage << " killed at " << fraction << " of " << seconds << " s");
      const auto before = file_hash(run.artifacts / artifact);
      const pid_t child = fork();
      if (child == 0) {
        const std::string line = run.command(stage, run.artifacts) + " > /dev/null 2>&1";
        execl("/bin/sh", "sh", "-c", ("exec " + line).c_str(), static_cast<char*>(nullptr));
        _exit(127);
      }
      std::this_thread::sleep_for(std::chrono::duration<double>(fraction * seconds));
      kill(child, SIGKILL);
      int status = 0;
      waitpid(child, &status, 0);
      // Wherever the kill hit: the old file untouched, or a complete new artifact.
      if (file_hash(run.artifacts / artifact) != before) {
        const auto file = io::Hdf5File::open_read_only((run.artifacts / artifact).string());
        CHECK(io::artifact_data_sha256(file) == file.string_attribute("/", "data_sha256"));
      }
      const auto result = run.run(stage);
      INFO(result.output);
      CHECK(result.exit_code == 0);
      const auto left = leftovers(run.artifacts);
      INFO("left: " << (left.empty() ? "" : left.front()));
      CHECK(left.empty());
    }
  }
}
