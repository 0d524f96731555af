#pragma once
// The tiny camera of the kirchhoff-sim stage tests (test_kirchhoff_*.cpp, test_misalignment_
// stage.cpp): its config, a run folder with ura and fzp-mask made, a run killed at its first
// checkpoint, and a checkpoint file as damage or an older build would leave it.
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "common/io/hdf5_file.h"
#include "test_helpers.h"

namespace lwir::test::kirchhoff {

using Catch::Matchers::Contains;

// The tiny camera with `nodes` spectral nodes (many, so that a run lasts long enough to be killed
// in the middle) and `misalignment` simulation keys (a members fragment).
inline std::string tiny_config(int nodes, double checkpoint_interval_s,
                               const std::string& misalignment = "") {
  auto config = test::tiny_camera_config();
  config["spectrum"]["nodes"] = nodes;
  config["simulation"] = test::json_members(
      fmt::format(R"("checkpoint_interval_s": {}{})", checkpoint_interval_s, misalignment));
  return config.dump(2);
}

struct TinyRun;
std::string kill_after_first_checkpoint(const TinyRun& run);

struct TinyRun {
  test::ScratchDirectory scratch{"kirchhoff"};
  std::filesystem::path config = scratch / "tiny.json";
  std::filesystem::path artifacts = scratch / "artifacts";
  std::string command(const std::string& stage, const std::string& extra = "") const {
    return test::stage_binary(stage) + " --config " + config.string() + " --artifacts " +
           artifacts.string() + " " + extra;
  }
  void prepare(int nodes, double interval) {
    test::write_text(config, tiny_config(nodes, interval));
    REQUIRE(test::run_command(command("ura")).exit_code == 0);
    REQUIRE(test::run_command(command("fzp-mask")).exit_code == 0);
  }
  std::vector<float> matrix(const std::string& name = "F.h5") const {
    return io::Hdf5File::open_read_only((artifacts / name).string()).read<float>("/F").data;
  }
};

// Runs kirchhoff-sim until its first checkpoint is written, where it holds (the stage's hold
// point, common/core/hold_point.h), and kills it there with SIGKILL: mid-run on any machine.
// Returns what it printed.
inline std::string kill_after_first_checkpoint(const TinyRun& run) {
  const auto held = run.artifacts / "held-after-checkpoint";
  test::BackgroundCommand child("env LWIR_HOLD_AFTER_CHECKPOINT=" + held.string() + " " +
                                run.command("kirchhoff-sim", "--threads 1"));
  const bool reached = test::wait_until([&] { return std::filesystem::exists(held); });
  INFO(child.output());
  REQUIRE(reached);
  child.kill(SIGKILL);
  child.finish();
  std::filesystem::remove(held);
  return child.output();
}

// A checkpoint file's contents, to rewrite one as damage or an older build would leave it.
struct StoredCheckpoint {
  std::string identity, data_sha256;
  std::vector<std::uint64_t> directions;
  std::vector<std::uint8_t> done;
  io::Array<float> columns;

  static StoredCheckpoint read(const std::string& path) {
    const auto file = io::Hdf5File::open_read_only(path);
    return {file.string_attribute("/", "identity"), file.string_attribute("/", "data_sha256"),
            file.read<std::uint64_t>("/directions").data, file.read<std::uint8_t>("/done").data,
            file.read<float>("/columns")};
  }
  void write(const std::string& path) const {
    auto file = io::Hdf5File::create(path);
    file.set_attribute("/", "identity", identity);
    file.set_attribute("/", "data_sha256", data_sha256);
    file.write("/directions", directions, {directions.size()});
    file.write("/done", done, {done.size()});
    file.write("/columns", columns.data, columns.shape);
    file.close();
  }
};

// A reference F of `directions` columns, and a second run of the same camera (the reference's
// FFT wisdom) killed after its first checkpoint: what the checkpoint tests start from.
struct InterruptedRun {
  TinyRun reference, interrupted;
  std::vector<float> expected;  // the reference F
  std::string checkpoint;       // the interrupted run's checkpoint

  explicit InterruptedRun(int directions) {
    reference.prepare(directions, 120);
    REQUIRE(test::run_command(reference.command("kirchhoff-sim", "--threads 2")).exit_code == 0);
    expected = reference.matrix();
    interrupted.prepare(directions, 0);
    std::filesystem::copy(reference.artifacts / "fftw_wisdom",
                          interrupted.artifacts / "fftw_wisdom");
    kill_after_first_checkpoint(interrupted);
    checkpoint = (interrupted.artifacts / ".F.h5.checkpoint.h5").string();
  }
};

}  // namespace lwir::test::kirchhoff
