// lwir-kirchhoff-sim end to end on a tiny camera: output schema, kill -9 and resume, shards.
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

using namespace lwir;
using Catch::Matchers::Contains;

namespace {

// The tiny camera with `nodes` spectral nodes (many, so that a run lasts long enough to be killed
// in the middle) and `misalignment` simulation keys (a members fragment).
std::string tiny_config(int nodes, double checkpoint_interval_s,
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
std::string kill_after_first_checkpoint(const TinyRun& run) {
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

}  // namespace

TEST_CASE("lwir-kirchhoff-sim writes F with its schema", "[kirchhoff]") {
  TinyRun run;
  run.prepare(3, 120);
  const auto result = test::run_command(run.command("kirchhoff-sim"));
  REQUIRE(result.exit_code == 0);
  const auto file = io::Hdf5File::open_read_only((run.artifacts / "F.h5").string());
  CHECK(file.shape("/F") == io::Shape{21, 21});
  CHECK(file.shape("/directions") == io::Shape{21, 3});
  CHECK(file.shape("/wavelengths_um") == io::Shape{3});
  const auto weights = file.read<double>("/weights").data;
  CHECK(weights[0] + weights[1] + weights[2] == Approx(1.0));
  const auto f = file.read<float>("/F").data;
  for (float value : f) REQUIRE((value >= 0 && std::isfinite(value)));
  // Light from the central direction falls mostly on the sensor: the column sum is about the
  // open fraction of the mask times the sensor's cells (within diffraction losses).
  CHECK(file.string_attribute("/", "stage") == "kirchhoff-sim");
  for (const char* name : {"psf_0deg.png", "psf_45deg.png", "psf_corner.png"})
    CHECK(std::filesystem::exists(run.artifacts / name));
  CHECK_FALSE(std::filesystem::exists(run.artifacts / ".F.h5.checkpoint.h5"));

  // The regularised inverse of that F.
  REQUIRE(test::run_command(run.command("tikhonov")).exit_code == 0);
  const auto fstar = io::Hdf5File::open_read_only((run.artifacts / "Fstar.h5").string());
  CHECK(fstar.shape("/Fstar") == io::Shape{21, 21});
  const auto mu = fstar.read<double>("/mu_sweep/mu").data;
  CHECK(fstar.double_attribute("/", "mu") >= mu.front());
  CHECK(fstar.double_attribute("/", "mu") <= mu.back());
  CHECK(fstar.double_attribute("/", "condition_number") > 1);
  CHECK(std::filesystem::exists(run.artifacts / "tikhonov_sweep.png"));

  // And its U* fit.
  const auto fit = test::run_command(run.command("bfgs-fit"));
  REQUIRE(fit.exit_code == 0);
  const auto ustar = io::Hdf5File::open_read_only((run.artifacts / "ustar.h5").string());
  CHECK(ustar.shape("/alpha") == io::Shape{1, 21});  // [terms][cells]
  CHECK(ustar.double_attribute("/", "objective") <=
        ustar.double_attribute("/", "initial_objective"));
  CHECK(ustar.double_attribute("/", "relative_error") < 1.0);
  CHECK(std::filesystem::exists(run.artifacts / "bfgs_convergence.png"));
  CHECK(ustar.string_attribute("/", "fit_objective") ==
        "Frobenius distance to F* + flat-field term");

  // The training-scene fit (ustar.objective "scenes"): a changed ustar slice reruns bfgs-fit
  // alone, and U* does better on the quality scenes than the Frobenius fit.
  const auto mean_ustar_psnr = [](const io::Hdf5File& artifact) {
    // [U^-1, U*, F*][scenes], against each scene's range
    const auto psnr = artifact.read<double>("/quality/psnr_range_db").data;
    const std::size_t scenes = psnr.size() / 3;
    double sum = 0;
    for (std::size_t k = 0; k < scenes; ++k) sum += psnr[scenes + k];
    return sum / double(scenes);
  };
  const double frobenius_psnr = mean_ustar_psnr(ustar);
  auto scene_config = nlohmann::json::parse(tiny_config(3, 120));
  scene_config["ustar"]["objective"] = "scenes";
  scene_config["ustar"]["scene_target"] = "fstar";
  scene_config["ustar"]["training_scenes"] = 64;
  test::write_text(run.config, scene_config.dump(2));
  REQUIRE(test::run_command(run.command("bfgs-fit")).exit_code == 0);
  const auto scene_fit = io::Hdf5File::open_read_only((run.artifacts / "ustar.h5").string());
  CHECK(scene_fit.string_attribute("/", "fit_objective") ==
        "mean |U* y - F* y|^2 over 64 training scenes");
  CHECK(mean_ustar_psnr(scene_fit) > frobenius_psnr);

  // A changed spectrum makes F.h5 stale: tikhonov refuses it and names the stage to rerun.
  test::write_text(run.config, tiny_config(4, 120));
  const auto stale = test::run_command(run.command("tikhonov"));
  CHECK(stale.exit_code == 1);
  CHECK_THAT(stale.output, Contains("F.h5: made from a different config") &&
                               Contains("rerun stage kirchhoff-sim"));
}

TEST_CASE("lwir-kirchhoff-sim: simulation.direction_samples averages each direction cell",
          "[kirchhoff]") {
  // The whole grid (its outermost cells' sub-directions reach beyond the centre samples' range)
  // with 3 x 3 directions per cell: a coded mask's shadow moves smoothly across a cell, so each
  // column keeps its power to a few %, and F moves, but not by much.
  TinyRun run;
  run.prepare(2, 120);
  REQUIRE(test::run_command(run.command("kirchhoff-sim")).exit_code == 0);
  const auto centre = run.matrix();
  auto config = nlohmann::json::parse(tiny_config(2, 120));
  config["simulation"]["direction_samples"] = 3;
  test::write_text(run.config, config.dump(2));
  const auto result = test::run_command(run.command("kirchhoff-sim"));
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  const auto mean = run.matrix();
  REQUIRE(mean.size() == centre.size());
  const std::size_t n = 21;
  double largest_change = 0, largest_power_change = 0;
  for (std::size_t j = 0; j < n; ++j) {
    double power_centre = 0, power_mean = 0;
    for (std::size_t i = 0; i < n; ++i) {
      power_centre += centre[i * n + j];
      power_mean += mean[i * n + j];
      largest_change =
          std::max(largest_change, double(std::abs(mean[i * n + j] - centre[i * n + j])));
    }
    largest_power_change = std::max(largest_power_change, std::abs(power_mean / power_centre - 1));
  }
  const double peak = *std::max_element(centre.begin(), centre.end());
  // Measured: column powers within 2.9 % (the solid angle's curvature and the shadow's edge
  // leaving the sensor, over this camera's wide cells), the largest element moved 16 % of the peak.
  CHECK(largest_power_change < 0.05);
  CHECK(largest_change > 1e-4 * peak);
  CHECK(largest_change < 0.3 * peak);
  const auto file = io::Hdf5File::open_read_only((run.artifacts / "F.h5").string());
  CHECK_THAT(file.string_attribute("/", "config_slice"), Contains("\"direction_samples\":3"));
}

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

TEST_CASE("lwir-kirchhoff-sim --output never replaces an artifact of the run", "[kirchhoff]") {
  TinyRun run;
  run.prepare(3, 120);
  REQUIRE(test::run_command(run.command("kirchhoff-sim")).exit_code == 0);
  const auto hash_of = [](const std::filesystem::path& path) {
    return test::run_command("sha256sum " + path.string()).output.substr(0, 64);
  };
  const auto before_f = hash_of(run.artifacts / "F.h5");
  const auto before_mask = hash_of(run.artifacts / "mask.h5");
  const auto columns_into = [&](const std::filesystem::path& output) {
    return test::run_command(
        run.command("kirchhoff-sim", "--directions 0:2,0:1 --output " + output.string()));
  };
  for (const char* name : {"F.h5", "mask.h5", "ustar.h5"}) {
    const auto refused = columns_into(run.artifacts / name);
    CAPTURE(name, refused.output);
    CHECK(refused.exit_code == 2);
    CHECK_THAT(refused.output, Contains("artifact of this run") && Contains(name));
  }
  // The same through another spelling of the run directory.
  const auto dotted = columns_into(run.artifacts / "." / "F.h5");
  CHECK(dotted.exit_code == 2);
  CHECK(hash_of(run.artifacts / "F.h5") == before_f);
  CHECK(hash_of(run.artifacts / "mask.h5") == before_mask);
  // Another artifact elsewhere, a non-HDF5 file and a directory are refused too.
  std::filesystem::copy_file(run.artifacts / "ura.h5", run.scratch / "copy.h5");
  auto refused = columns_into(run.scratch / "copy.h5");
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Contains("holds a ura/1 artifact"));
  test::write_text(run.scratch / "notes.txt", "keep me");
  CHECK(columns_into(run.scratch / "notes.txt").exit_code == 2);
  CHECK(test::run_command("cat " + (run.scratch / "notes.txt").string()).output == "keep me");
  CHECK(columns_into(run.scratch.path()).exit_code == 2);
  // A place that cannot be written is found before any column is computed.
  refused = columns_into(run.scratch / "notes.txt" / "columns.h5");
  CHECK(refused.exit_code == 1);
  CHECK_THAT(refused.output, Contains("--output") && !Contains("columns from"));
  // Its own earlier columns file may be written again.
  const auto own = run.scratch / "columns.h5";
  REQUIRE(columns_into(own).exit_code == 0);
  CHECK(columns_into(own).exit_code == 0);
  // A bare file name is a file in the current directory.
  const auto relative =
      test::run_command("cd " + run.scratch.path().string() + " && " +
                        run.command("kirchhoff-sim", "--directions 0:2,0:1 --output relative.h5"));
  INFO(relative.output);
  CHECK(relative.exit_code == 0);
  CHECK(std::filesystem::exists(run.scratch / "relative.h5"));
}

TEST_CASE("lwir-kirchhoff-sim: a mask shifted by one cell shifts F by one sensor cell",
          "[kirchhoff]") {
  TinyRun run;
  run.prepare(3, 120);
  REQUIRE(test::run_command(run.command("kirchhoff-sim")).exit_code == 0);
  const auto nominal = run.matrix();
  // The mask moved by +51 um (one cell of 3 x 17 um) along x: sensor cell (px, py) now sees
  // what (px - 1, py) saw, for every direction (the simulated mask is periodic, so this is exact
  // up to rounding); the direction grid stays nominal.
  test::write_text(run.config, tiny_config(3, 120, R"(, "mask_offset_x_um": 51)"));
  auto result = test::run_command(run.command("kirchhoff-sim"));
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  const auto shifted = run.matrix();
  const int w = 7, h = 3;
  const std::size_t n = std::size_t(w) * h;
  float peak = 0;
  for (float value : nominal) peak = std::max(peak, value);
  double worst = 0;
  for (int py = 0; py < h; ++py)
    for (int px = 1; px < w; ++px)
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t p = std::size_t(py) * w + px;
        worst = std::max(worst, double(std::abs(shifted[p * n + j] - nominal[(p - 1) * n + j])));
      }
  CHECK(worst < 1e-4 * peak);
  // And it did move: the unshifted comparison is far off.
  double unmoved = 0;
  for (std::size_t k = 0; k < nominal.size(); ++k)
    unmoved = std::max(unmoved, double(std::abs(shifted[k] - nominal[k])));
  CHECK(unmoved > 0.05 * peak);
  CHECK(io::Hdf5File::open_read_only((run.artifacts / "F.h5").string())
            .double_attribute("/", "mask_offset_x_um") == 51);

  // A changed gap changes F, more for a larger change; no gap at all is refused.
  double previous = 0;
  for (double gap : {20.0, 60.0}) {
    test::write_text(run.config, tiny_config(3, 120, fmt::format(R"(, "gap_change_um": {})", gap)));
    REQUIRE(test::run_command(run.command("kirchhoff-sim")).exit_code == 0);
    const auto changed = run.matrix();
    double difference = 0, norm = 0;
    for (std::size_t k = 0; k < nominal.size(); ++k) {
      difference += std::pow(double(changed[k]) - nominal[k], 2);
      norm += double(nominal[k]) * nominal[k];
    }
    const double relative = std::sqrt(difference / norm);
    CAPTURE(gap, relative);
    CHECK(relative > previous);
    CHECK(relative > 0.01);
    previous = relative;
  }
  // A roll of the mask changes F too (and is recorded).
  test::write_text(run.config, tiny_config(3, 120, R"(, "mask_roll_deg": 2)"));
  REQUIRE(test::run_command(run.command("kirchhoff-sim")).exit_code == 0);
  const auto rolled = run.matrix();
  double roll_difference = 0, roll_norm = 0;
  for (std::size_t k = 0; k < nominal.size(); ++k) {
    roll_difference += std::pow(double(rolled[k]) - nominal[k], 2);
    roll_norm += double(nominal[k]) * nominal[k];
  }
  CHECK(std::sqrt(roll_difference / roll_norm) > 0.005);
  CHECK(io::Hdf5File::open_read_only((run.artifacts / "F.h5").string())
            .double_attribute("/", "mask_roll_deg") == 2);
  test::write_text(run.config, tiny_config(3, 120, R"(, "gap_change_um": -400)"));
  result = test::run_command(run.command("kirchhoff-sim"));
  CHECK(result.exit_code == 2);
  CHECK_THAT(result.output, Contains("gap_change_um"));
}

TEST_CASE("lwir-misalignment: CW-SSIM falls with the error and the tolerance is reported",
          "[kirchhoff]") {
  TinyRun run;
  auto config = test::tiny_camera_config();
  config["misalignment"] = test::json_members(
      R"("offsets_um": [0, 20, 60], "gap_changes_um": [0, 40], "rolls_deg": [0, 2])");
  test::write_text(run.config, config.dump(2));
  for (const char* stage : {"ura", "fzp-mask", "kirchhoff-sim", "tikhonov", "bfgs-fit"})
    REQUIRE(test::run_command(run.command(stage)).exit_code == 0);
  const auto result = test::run_command(run.command("misalignment"));
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  CHECK_THAT(result.output, Contains("offset_um = 0: CW-SSIM 1.0000"));
  std::ifstream in(run.artifacts / "misalignment.json");
  const auto table = nlohmann::json::parse(in);
  const auto offsets = table["offset_um"]["cw_ssim"].get<std::vector<double>>();
  REQUIRE(offsets.size() == 3);
  CHECK(offsets[1] < offsets[0]);
  CHECK(offsets[2] < offsets[1]);
  CHECK(table["gap_change_um"]["cw_ssim"][1].get<double>() < 1.0);
  // In kelvin: no change at 0, a change growing with the offset; the error from the truth at
  // 0 is the nominal camera's own.
  const auto change_k = table["offset_um"]["rms_change_k"].get<std::vector<double>>();
  const auto error_k = table["offset_um"]["rms_error_k"].get<std::vector<double>>();
  REQUIRE(change_k.size() == 3);
  CHECK(change_k[0] == 0.0);
  CHECK(change_k[1] > 0.0);
  CHECK(change_k[2] > change_k[1]);
  CHECK(error_k[0] > 0.0);
  CHECK(error_k[2] > error_k[0]);
  CHECK(std::filesystem::exists(run.artifacts / "misalignment.png"));
  {
    // Its real inputs, and a data hash that covers the table (not the hash of nothing).
    const auto artifact =
        io::Hdf5File::open_read_only((run.artifacts / "misalignment.h5").string());
    const auto inputs = nlohmann::json::parse(artifact.string_attribute("/", "inputs"));
    std::vector<std::string> stages;
    for (const auto& input : inputs) stages.push_back(input.at("stage").get<std::string>());
    CHECK(stages == std::vector<std::string>{"fzp-mask", "kirchhoff-sim", "bfgs-fit"});
    CHECK(artifact.string_attribute("/", "data_sha256") !=
          "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    CHECK(artifact.exists("/table"));
  }
  // Four perturbed cameras x 21 columns (the lace covers the whole grid by default).
  CHECK_THAT(result.output, Contains("84 columns simulated, 0 from the column cache"));

  // A rerun reuses every cached column and scores the same; shards fill the cache between them.
  const auto again = test::run_command(run.command("misalignment"));
  REQUIRE(again.exit_code == 0);
  CHECK_THAT(again.output, Contains("0 columns simulated, 84 from the column cache"));
  std::ifstream in_again(run.artifacts / "misalignment.json");
  CHECK(nlohmann::json::parse(in_again) == table);
  std::filesystem::remove_all(run.artifacts / "column_cache");
  const auto first = test::run_command(run.command("misalignment", "--shard 0/2"));
  INFO(first.output);
  REQUIRE(first.exit_code == 0);
  CHECK_THAT(first.output, Contains("shard 0/2: 42 columns simulated, 0 from the column cache"));
  const auto second = test::run_command(run.command("misalignment", "--shard 1/2"));
  CHECK(second.exit_code == 0);
  CHECK_THAT(second.output, Contains("shard 1/2: 42 columns simulated, 0 from the column cache"));
  const auto scored = test::run_command(run.command("misalignment"));
  CHECK_THAT(scored.output, Contains("0 columns simulated, 84 from the column cache"));
  std::ifstream in_scored(run.artifacts / "misalignment.json");
  CHECK(nlohmann::json::parse(in_scored) == table);
  // A damaged cache entry is recomputed, not trusted, and the scores stay the same.
  std::size_t entries = 0;
  for (const auto& item :
       std::filesystem::recursive_directory_iterator(run.artifacts / "column_cache"))
    if (item.is_regular_file() && entries++ == 0) test::write_text(item.path(), "not HDF5");
  CHECK(entries == 84);
  const auto damaged = test::run_command(run.command("misalignment"));
  INFO(damaged.output);
  REQUIRE(damaged.exit_code == 0);
  CHECK_THAT(damaged.output, Contains("1 columns simulated, 83 from the column cache"));
  std::ifstream in_damaged(run.artifacts / "misalignment.json");
  CHECK(nlohmann::json::parse(in_damaged) == table);
  // A bounded target needs only its patch's columns: 4 cameras x 5 x 3.
  config["misalignment"]["target_cells"] = {5, 3};
  test::write_text(run.config, config.dump(2));
  std::filesystem::remove_all(run.artifacts / "column_cache");
  const auto bounded = test::run_command(run.command("misalignment"));
  INFO(bounded.output);
  REQUIRE(bounded.exit_code == 0);
  CHECK_THAT(bounded.output, Contains("60 columns simulated, 0 from the column cache; target 5x3"));
  config["misalignment"]["target_cells"] = {9, 3};
  test::write_text(run.config, config.dump(2));
  const auto too_big = test::run_command(run.command("misalignment"));
  CHECK(too_big.exit_code == 2);
  CHECK_THAT(too_big.output,
             Contains("misalignment.target_cells: 9x3 cells exceed the camera's 7x3"));
  config["misalignment"].erase("target_cells");
  test::write_text(run.config, config.dump(2));
  const auto bad_shard = test::run_command(run.command("misalignment", "--shard 2/2"));
  CHECK(bad_shard.exit_code == 2);
  CHECK_THAT(bad_shard.output, Contains("--shard: '2/2' is not I/N"));
}

TEST_CASE("lwir-kirchhoff-sim --directions: the chosen columns of F, bit for bit, cached",
          "[kirchhoff]") {
  TinyRun run;
  run.prepare(3, 120);
  const auto check_columns = [&](const std::string& misalignment) {
    test::write_text(run.config, tiny_config(3, 120, misalignment));
    REQUIRE(test::run_command(run.command("kirchhoff-sim")).exit_code == 0);
    const auto full = run.matrix();  // [21 cells][21 directions]
    const auto output = run.scratch / "columns.h5";
    std::filesystem::remove(output);
    const auto result = test::run_command(
        run.command("kirchhoff-sim", "--directions 2:5,1:3 --output " + output.string()));
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    const auto file = io::Hdf5File::open_read_only(output.string());
    CHECK(file.string_attribute("/", "schema") == "F-columns/1");
    const auto chosen = file.read<std::uint64_t>("/direction_index").data;
    CHECK(chosen == std::vector<std::uint64_t>{9, 10, 11, 16, 17, 18});  // iy * 7 + ix
    const auto columns = file.read<float>("/F");
    REQUIRE(columns.shape == io::Shape{21, 6});
    for (std::size_t p = 0; p < 21; ++p)
      for (std::size_t k = 0; k < chosen.size(); ++k)
        REQUIRE(columns.data[p * 6 + k] == full[p * 21 + chosen[k]]);  // bit for bit
    return result.output;
  };
  SECTION("nominal camera, cache reuse, damaged and stale entries") {
    CHECK_THAT(check_columns(""), Contains("0 columns from"));
    CHECK_THAT(check_columns(""), Contains("6 columns from"));  // all from the cache
    // A damaged entry is recomputed (and the columns still match F).
    std::filesystem::path entry;
    for (const auto& item :
         std::filesystem::recursive_directory_iterator(run.artifacts / "column_cache"))
      if (item.path().filename() == "d000010.h5") entry = item.path();
    REQUIRE(!entry.empty());
    test::write_text(entry, "damaged");
    CHECK_THAT(check_columns(""), Contains("5 columns from"));
    // A list file: its order, comments; errors name the file and line.
    test::write_text(run.scratch / "list.txt", "20  # the last\n\n3\n");
    const auto listed = run.scratch / "listed.h5";
    REQUIRE(test::run_command(run.command("kirchhoff-sim", "--directions @" +
                                                               (run.scratch / "list.txt").string() +
                                                               " --output " + listed.string()))
                .exit_code == 0);
    CHECK(io::Hdf5File::open_read_only(listed.string())
              .read<std::uint64_t>("/direction_index")
              .data == std::vector<std::uint64_t>{20, 3});
    test::write_text(run.scratch / "bad.txt", "3\n21\n");
    auto bad = test::run_command(run.command(
        "kirchhoff-sim",
        "--directions @" + (run.scratch / "bad.txt").string() + " --output " + listed.string()));
    CHECK(bad.exit_code == 2);
    CHECK_THAT(bad.output, Contains("bad.txt:2"));
    for (const char* spec : {"0:8,0:1", "3:3,0:1", "x", "0:2"}) {
      bad = test::run_command(run.command(
          "kirchhoff-sim", fmt::format("--directions {} --output {}", spec, listed.string())));
      CAPTURE(spec, bad.output);
      CHECK(bad.exit_code == 2);
      CHECK_THAT(bad.output, Contains("--directions"));
    }
    bad = test::run_command(run.command("kirchhoff-sim", "--directions 0:1,0:1"));
    CHECK(bad.exit_code == 2);
    CHECK_THAT(bad.output, Contains("--output"));
    // An option given twice is refused, not read as the last one.
    bad = test::run_command(run.command(
        "kirchhoff-sim", "--directions 0:1,0:1 --directions 2:3,0:1 --output " + listed.string()));
    CHECK(bad.exit_code == 2);
    CHECK_THAT(bad.output, Contains("option --directions given twice"));
    // A list file that is not there: the system's reason and where it was looked for.
    bad = test::run_command(
        run.command("kirchhoff-sim", "--directions @no/such/list.txt --output " + listed.string()));
    CHECK(bad.exit_code == 2);
    CHECK_THAT(bad.output, Contains("No such file or directory") && Contains("/no/such/list.txt"));
  }
  SECTION("a misaligned camera: its own columns, not the nominal ones from the cache") {
    check_columns("");
    const auto output =
        check_columns(R"(, "mask_offset_x_um": 20, "gap_change_um": 30, "mask_roll_deg": 1)");
    CHECK_THAT(output, Contains("0 columns from"));
  }
}

TEST_CASE("a phase-etched zone-plate mask: mask.h5 records the etch, F follows it",
          "[kirchhoff][phase]") {
  TinyRun amplitude;
  amplitude.prepare(1, 120);
  REQUIRE(test::run_command(amplitude.command("kirchhoff-sim")).exit_code == 0);
  // An amplitude mask.h5 holds no phase element (it is what it was before phase masks).
  CHECK_FALSE(io::Hdf5File::open_read_only((amplitude.artifacts / "mask.h5").string())
                  .exists("/phase_element"));

  TinyRun phase;
  auto config = nlohmann::json::parse(tiny_config(1, 120));
  config["mask"]["transmission"] = "phase";
  config["mask"]["material"] = "silicon";
  test::write_text(phase.config, config.dump(2));
  REQUIRE(test::run_command(phase.command("ura")).exit_code == 0);
  REQUIRE(test::run_command(phase.command("fzp-mask")).exit_code == 0);
  const auto mask = io::Hdf5File::open_read_only((phase.artifacts / "mask.h5").string());
  const auto element = nlohmann::json::parse(mask.string_attribute("/", "phase_element"));
  CHECK(element["transmission"] == "phase");
  CHECK(element["material"]["name"] == "silicon");
  // The pi step at the design wavelength (10 um): 10 / (2 (3.418 - 1)).
  CHECK(element["etch_depth_um"].get<double>() == Approx(2.068).margin(0.003));
  REQUIRE(test::run_command(phase.command("kirchhoff-sim")).exit_code == 0);
  const auto f_amplitude = amplitude.matrix(), f_phase = phase.matrix();
  REQUIRE(f_amplitude.size() == f_phase.size());
  // Every pixel of the plate transmits: more light on the sensor (much of it still falls beside
  // the tiny sensor), and not the amplitude F.
  double sum_amplitude = 0, sum_phase = 0, differences = 0;
  for (std::size_t i = 0; i < f_phase.size(); ++i) {
    sum_amplitude += f_amplitude[i];
    sum_phase += f_phase[i];
    differences += std::abs(f_phase[i] - f_amplitude[i]);
  }
  // (1.09x on this camera's 3-zone plates, whose amplitude mask already opens zones 1 and 3; the
  // silicon's absorption takes part of the rest.)
  CHECK(sum_phase > 1.05 * sum_amplitude);
  CHECK(differences > 0.2 * sum_amplitude);

  // Columns on demand are cached under the mask's data hash, which covers the etch depth: a
  // changed depth is never served the old columns.
  const auto columns = [&](const std::string& name) {
    return test::run_command(phase.command(
        "kirchhoff-sim", "--directions 0:7,0:3 --output " + (phase.scratch / name).string()));
  };
  const auto first = columns("first.h5");
  REQUIRE(first.exit_code == 0);
  CHECK_THAT(first.output, Contains("0 columns from"));
  CHECK_THAT(columns("again.h5").output, Contains("21 columns from"));
  config["mask"]["etch_depth_um"] = 1.5;
  test::write_text(phase.config, config.dump(2));
  REQUIRE(test::run_command(phase.command("fzp-mask")).exit_code == 0);
  const auto changed = columns("changed.h5");
  REQUIRE(changed.exit_code == 0);
  CHECK_THAT(changed.output, Contains("0 columns from"));
  const auto read = [&](const std::string& name) {
    return io::Hdf5File::open_read_only((phase.scratch / name).string()).read<float>("/F").data;
  };
  CHECK(read("first.h5") == read("again.h5"));
  CHECK(read("first.h5") != read("changed.h5"));
}

TEST_CASE("a material table that misses a wavelength is refused, naming the table",
          "[kirchhoff][phase]") {
  TinyRun run;
  auto config = nlohmann::json::parse(tiny_config(3, 120));
  config["mask"]["transmission"] = "phase";
  config["mask"]["material"] = "table";
  config["mask"]["etch_depth_um"] = 2.0;
  // Covers the design wavelength (10 um) but not the spectrum's 8-14 um nodes.
  config["mask"]["material_table"] = nlohmann::json::parse(
      R"({"name": "narrow", "source": "test", "wavelength_um": [9, 11], "n": [3.42, 3.42],
          "kappa": [0, 0]})");
  test::write_text(run.config, config.dump(2));
  REQUIRE(test::run_command(run.command("ura")).exit_code == 0);
  REQUIRE(test::run_command(run.command("fzp-mask")).exit_code == 0);
  const auto result = test::run_command(run.command("kirchhoff-sim"));
  CHECK(result.exit_code == 2);  // a config error
  CHECK_THAT(result.output, Contains("material narrow") && Contains("mask.material_table"));
  CHECK_FALSE(std::filesystem::exists(run.artifacts / "F.h5"));
  // Without an etch depth the pi step needs n at the design wavelength: refused by fzp-mask.
  config["mask"].erase("etch_depth_um");
  config["mask"]["material_table"]["wavelength_um"] = {12, 13};
  test::write_text(run.config, config.dump(2));
  const auto mask = test::run_command(run.command("fzp-mask"));
  CHECK(mask.exit_code == 2);
  CHECK_THAT(mask.output, Contains("material narrow") && Contains("10 um"));
}
