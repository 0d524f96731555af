#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "common/core/errors.h"
#include "common/io/artifact.h"
#include "test_helpers.h"

using namespace lwir::io;
using Catch::Matchers::Contains;

namespace {

Provenance sample_provenance(const std::string& slice = R"({"ura":{"q":7}})") {
  return Provenance{"ura", "1", "ura/1", "configs/x.json", slice, "sha-of-slice", {}, {}};
}

std::vector<std::filesystem::path> files_in(const std::filesystem::path& directory) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) files.push_back(entry);
  return files;
}

// The child holds its state (pause) until killed, so this waits as long as a slow machine needs.
void wait_for_file(const std::filesystem::path& path) {
  REQUIRE(lwir::test::wait_until([&] { return std::filesystem::exists(path); }));
}

// Child: starts an artifact, writes a dataset, signals readiness, then hangs until killed.
pid_t start_hanging_writer(const std::filesystem::path& target, const std::filesystem::path& ready,
                           bool with_handlers) {
  const pid_t child = fork();
  if (child == 0) {
    if (with_handlers) install_cleanup_signal_handlers();
    ArtifactWriter writer(target.string(), sample_provenance());
    writer.write("/data", std::vector<double>(1000, 1.0), {1000});
    writer.file().flush();
    lwir::test::write_text(ready, "ready");
    pause();
    _exit(0);
  }
  return child;
}

}  // namespace

TEST_CASE("a committed artifact carries provenance and a verifiable data hash", "[artifact]") {
  lwir::test::ScratchDirectory scratch("artifact");
  const auto path = scratch / "ura.h5";
  Provenance provenance = sample_provenance();
  provenance.inputs.push_back({"upstream", "a/up.h5", "abc", "def", {}});
  ArtifactWriter writer(path.string(), provenance);
  writer.write("/pattern", std::vector<std::uint8_t>{1, 0, 0, 1, 1, 0}, {2, 3});
  writer.write("/group/values", std::vector<double>{0.5, 1.5}, {2});
  CHECK_FALSE(std::filesystem::exists(path));  // nothing under the final name before commit
  writer.commit();
  REQUIRE(std::filesystem::exists(path));
  CHECK(files_in(scratch.path()).size() == 1);  // the temporary is gone

  const auto file = Hdf5File::open_read_only(path.string());
  CHECK(file.string_attribute("/", "stage") == "ura");
  CHECK(file.string_attribute("/", "config_slice") == R"({"ura":{"q":7}})");
  CHECK(file.string_attribute("/", "config_sha256") == "sha-of-slice");
  CHECK_THAT(file.string_attribute("/", "inputs"), Contains("\"path\":\"a/up.h5\""));
  CHECK_THAT(file.string_attribute("/", "library_versions"), Contains("hdf5"));
  CHECK_FALSE(file.string_attribute("/", "code_version").empty());
  CHECK(file.string_attribute("/", "data_sha256") == artifact_data_sha256(file));
  CHECK(file.read<std::uint8_t>("/pattern").shape == Shape{2, 3});

  const auto input =
      open_input_artifact(path.string(), "ura", "ura/1", "sha-of-slice", R"({"ura":{"q":7}})");
  CHECK(input.read<double>("/group/values", {2}).data == std::vector<double>{0.5, 1.5});
  CHECK(input.record().data_sha256 == file.string_attribute("/", "data_sha256"));
}

TEST_CASE("an abandoned writer leaves no output", "[artifact]") {
  lwir::test::ScratchDirectory scratch("abandon");
  {
    ArtifactWriter writer((scratch / "F.h5").string(), sample_provenance());
    writer.write("/F", std::vector<float>(64, 1.0f), {8, 8});
  }
  CHECK(files_in(scratch.path()).empty());
}

TEST_CASE("NaN or inf where a number is promised: refused naming the dataset or key, nothing left",
          "[artifact]") {
  lwir::test::ScratchDirectory scratch("nan");
  const auto path = (scratch / "F.h5").string();
  std::vector<float> values(64, 1.0f);
  values[9] = std::numeric_limits<float>::quiet_NaN();
  values[20] = std::numeric_limits<float>::infinity();
  {
    ArtifactWriter writer(path, sample_provenance());
    CHECK_THROWS_WITH(writer.write("/F", values, {8, 8}),
                      Contains("dataset /F: 2 of 64 values are NaN or infinite") &&
                          Contains("the first at index 9"));
  }
  {
    ArtifactWriter writer(path, sample_provenance());
    const nlohmann::json table = {{"points", {{{"mtf50", 0.3}}, {{"mtf50", std::nan("")}}}}};
    CHECK_THROWS_WITH(write_json_attribute(writer, "table", table),
                      Contains("attribute table") && Contains("table.points[1].mtf50"));
  }
  CHECK(files_in(scratch.path()).empty());
  // NaN as a documented "no value" is written, and inf is still refused.
  {
    ArtifactWriter writer(path, sample_provenance());
    DatasetOptions missing;
    missing.nan_means_missing = true;
    writer.write("/scores", std::vector<double>{1.0, std::nan("")}, {2}, missing);
    CHECK_THROWS(writer.write("/other", std::vector<double>{1.0, HUGE_VAL}, {2}, missing));
    writer.write("/F", std::vector<float>(4, 2.0f), {2, 2});
    writer.commit();
  }
  CHECK(std::filesystem::exists(path));
}

TEST_CASE("kill -9 mid-write leaves no final file, and the next writer clears the leftover",
          "[artifact]") {
  lwir::test::ScratchDirectory scratch("kill9");
  const auto target = scratch / "F.h5";
  const pid_t child = start_hanging_writer(target, scratch / "ready", false);
  wait_for_file(scratch / "ready");
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  CHECK_FALSE(std::filesystem::exists(target));
  CHECK(files_in(scratch.path()).size() == 2);  // "ready" and the dead writer's temporary

  ArtifactWriter writer(target.string(), sample_provenance());
  writer.write("/F", std::vector<float>(4, 2.0f), {2, 2});
  writer.commit();
  CHECK(files_in(scratch.path()).size() == 2);  // "ready" and F.h5
  CHECK(std::filesystem::exists(target));
}

TEST_CASE("SIGTERM mid-write removes the temporary", "[artifact]") {
  lwir::test::ScratchDirectory scratch("sigterm");
  const pid_t child = start_hanging_writer(scratch / "F.h5", scratch / "ready", true);
  wait_for_file(scratch / "ready");
  kill(child, SIGTERM);
  int status = 0;
  waitpid(child, &status, 0);
  CHECK(WIFSIGNALED(status));
  CHECK(files_in(scratch.path()).size() == 1);  // only "ready"
}

TEST_CASE("the reader refuses other stages, other configs, corrupt data and wrong shapes",
          "[artifact]") {
  lwir::test::ScratchDirectory scratch("refuse");
  const auto path = (scratch / "ura.h5").string();
  {
    ArtifactWriter writer(path, sample_provenance());
    writer.write("/pattern", std::vector<std::uint8_t>(6, 1), {2, 3});
    writer.commit();
  }
  const std::string slice = R"({"ura":{"q":7}})";
  CHECK_THROWS_WITH(open_input_artifact(path, "mask", "mask/1", "sha-of-slice", slice),
                    Contains("made by stage 'ura', expected stage 'mask'"));
  CHECK_THROWS_WITH(open_input_artifact(path, "ura", "ura/2", "sha-of-slice", slice),
                    Contains("schema 'ura/1'"));
  CHECK_THROWS_WITH(open_input_artifact(path, "ura", "ura/1", "other", R"({"ura":{"q":11}})"),
                    Contains("made from a different config") && Contains(R"({"ura":{"q":11}})"));
  CHECK_THROWS_WITH(open_input_artifact((scratch / "missing.h5").string(), "ura", "ura/1", "x", ""),
                    Contains("missing.h5: missing or not an HDF5 file"));
  {
    const auto input = open_input_artifact(path, "ura", "ura/1", "sha-of-slice", slice);
    CHECK_THROWS_WITH(input.read<std::uint8_t>("/pattern", {3, 2}),
                      Contains("shape [2, 3], expected [3, 2]"));
    CHECK_THROWS_WITH(input.read<double>("/pattern", {2, 3}),
                      Contains("element type is uint8, expected float64"));
    CHECK_THROWS_WITH(input.read<double>("/nothing", {1}), Contains("missing dataset /nothing"));
  }  // closed, so that it can be reopened for writing

  // Corrupt one byte of the pattern in place: the data hash no longer matches.
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    const hid_t dataset = H5Dopen2(file, "/pattern", H5P_DEFAULT);
    const std::vector<std::uint8_t> changed = {1, 1, 1, 1, 1, 0};
    H5Dwrite(dataset, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, changed.data());
    H5Dclose(dataset);
    H5Fclose(file);
  }
  CHECK_THROWS_WITH(open_input_artifact(path, "ura", "ura/1", "sha-of-slice", slice),
                    Contains("corrupt artifact"));
}
