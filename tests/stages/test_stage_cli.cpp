// Runs the lwir-ura executable as a user would: exit codes, messages, and what it writes.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "common/core/sha256.h"
#include "common/io/artifact.h"
#include "common/ura/circulant_operator.h"
#include "common/ura/ura_artifact.h"
#include "test_helpers.h"

using namespace lwir;
using Catch::Matchers::Contains;

namespace {

test::CommandResult run_ura(const test::ScratchDirectory& scratch, const std::string& config_text,
                            const std::string& extra = "") {
  const auto config = scratch / "run.json";
  test::write_text(config, config_text);
  return test::run_command(test::stage_binary("ura") + " --config " + config.string() +
                           " --artifacts " + (scratch / "artifacts").string() + " " + extra);
}

}  // namespace

TEST_CASE("lwir-ura: config errors exit 2, name the key and write nothing", "[cli]") {
  test::ScratchDirectory scratch("cli-config");
  const std::pair<const char*, const char*> cases[] = {
      {R"({"ura": {"q": 6}})", "ura.q: 6 is not a prime power"},
      {R"({"ura": {"q": true}})", "ura.q: must be an integer, got a boolean"},
      {R"({"ura": {"q": 5000}})", "ura.q: 5000 is out of range"},
      {R"({"ura": {"q": 107, "shape": [1, 2]}})", "ura.shape: unknown key"},
      {R"({"ura": {"q": 107}, "lens": {}})", "lens: unknown section"},
      {R"({"ura": {"q": 107)", "not valid JSON"},
      // JSON keeps the last of two equal keys silently; a number beyond double names its key.
      {R"({"ura": {"q": 7, "q": 107}})", "ura.q: the key is given twice"},
      {R"({"ura": {"q": 25}, "misalignment": {"target_cells": [15.5, 11]}})",
       "misalignment.target_cells: 15.5 is not a whole number of cells"},
      {R"({"ura": {"q": 25, "target_aspect": 1.4}, "misalignment": {"target_cells": [40, 11]}})",
       "misalignment.target_cells: 40x11 cells exceed the camera's 31x21"},
      {R"({"ura": {"q": 107}, "misalignment": {"offsets_um": [0, 1e999]}})",
       "misalignment.offsets_um[1]: not valid JSON: [json.exception.out_of_range.406] number "
       "overflow parsing '1e999'"},
  };
  for (const auto& [text, message] : cases) {
    INFO(text);
    const auto result = run_ura(scratch, text);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains("run.json: ") && Contains(message));
    CHECK_FALSE(std::filesystem::exists(scratch / "artifacts"));
  }
  // Nesting is bounded: a clear error naming where, never a crash.
  const auto deep = run_ura(
      scratch, R"({"ura": {"q": 7, "x": )" + std::string(100, '[') + std::string(100, ']') + "}}");
  CHECK(deep.exit_code == 2);
  CHECK_THAT(deep.output, Contains("ura.x[0]") && Contains("nested deeper than 64 levels"));
  CHECK(test::run_command(test::stage_binary("ura") + " --bogus").exit_code == 2);
  CHECK(test::run_command(test::stage_binary("ura") + " --config").exit_code == 2);
  // An option in place of a value is a usage error that names both, not a directory "--threads".
  const auto swallowed =
      test::run_command(test::stage_binary("ura") + " --config " +
                        (scratch / "none.json").string() + " --artifacts --threads 1");
  CHECK(swallowed.exit_code == 2);
  CHECK_THAT(swallowed.output, Contains("--artifacts needs a value, got the option --threads"));
  CHECK_FALSE(std::filesystem::exists("--threads"));
  // An empty value (an unset shell variable) is refused, not replaced by artifacts/<config name>.
  test::write_text(scratch / "empty.json", R"({"ura": {"q": 7}})");
  const auto empty =
      test::run_command("cd " + scratch.path().string() + " && " + test::stage_binary("ura") +
                        " --config empty.json --artifacts ''");
  CHECK(empty.exit_code == 2);
  CHECK_THAT(empty.output, Contains("--artifacts: the value is empty"));
  CHECK_FALSE(std::filesystem::exists(scratch / "artifacts"));
  CHECK(test::run_command(test::stage_binary("ura") + " --config /nonexistent.json").exit_code ==
        2);
}

TEST_CASE("every section's parser refuses a bad value with exit 2, naming its key", "[cli]") {
  // One bad value per config module on the demo config, through a stage (which validates the
  // whole file before it touches anything): the exit code is the config error's whatever module
  // notices it, and the message names the file and the key.
  test::ScratchDirectory scratch("cli-every-section");
  std::ifstream in(std::string(LWIR_SOURCE_DIR) + "/configs/demo.json");
  const auto demo = nlohmann::json::parse(in);
  const std::tuple<const char*, const char*, const char*> cases[] = {
      {"/ura/target_aspect", "0", "ura.target_aspect"},
      {"/geometry/binning", "0", "geometry.binning"},
      {"/mask/kind", "\"lens\"", "mask.kind"},
      {"/mask/equalise_percentile", "150", "mask.equalise_percentile"},
      {"/spectrum/nodes", "0", "spectrum.nodes"},
      {"/simulation/max_sample_pitch_wavelengths", "-1", "simulation.max_sample_pitch_wavelengths"},
      {"/simulation/direction_samples", "0", "simulation.direction_samples"},
      {"/noise/relative_sigma", "2", "noise.relative_sigma"},
      {"/noise/model", "\"shot\"", "noise.model"},
      {"/tikhonov/mu_points", "1", "tikhonov.mu_points"},
      {"/ustar/terms", "0", "ustar.terms"},
      {"/sensor_sim/flat_frames", "-1", "sensor_sim.flat_frames"},
      {"/flat_field/cold_level", "\"warm\"", "flat_field.cold_level"},
      {"/reconstruct/method", "\"magic\"", "reconstruct.method"},
      {"/reconstruct/input_kind", "\"counts\"", "reconstruct.input_kind"},
      {"/kaist_synth/train_stride", "0", "kaist_synth.train_stride"},
      {"/misalignment/tolerance_level", "-1", "misalignment.tolerance_level"},
      {"/mtf/patch_rows", "1", "mtf.patch_rows"},
      {"/mtf/decoders", "[\"decoder\"]", "mtf.decoders"},
      {"/calibrate/max_iterations", "0", "calibrate.max_iterations"},
  };
  for (const auto& [pointer, value, key] : cases) {
    auto config = demo;
    config[nlohmann::json::json_pointer(pointer)] = nlohmann::json::parse(value);
    INFO(pointer << " = " << value);
    const auto result = run_ura(scratch, config.dump(2));
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains(std::string("run.json: ") + key));
    CHECK_FALSE(std::filesystem::exists(scratch / "artifacts"));
  }
}

TEST_CASE("lwir-ura: help, version, describe and print-slice", "[cli]") {
  test::ScratchDirectory scratch("cli-info");
  const auto help = test::run_command(test::stage_binary("ura") + " --help");
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.output, Contains("--print-slice") && Contains("Exit codes"));
  const auto version = test::run_command(test::stage_binary("ura") + " --version");
  CHECK(version.exit_code == 0);
  CHECK_THAT(version.output, Contains("stage version 1") && Contains("fftw"));
  const auto describe = test::run_command(test::stage_binary("ura") + " --describe");
  CHECK_THAT(describe.output, Contains(R"("sections":["ura"])"));
  const auto slice =
      run_ura(scratch, R"({"ura": {"target_aspect": 1.4, "q": 25}})", "--print-slice");
  CHECK(slice.exit_code == 0);
  CHECK(slice.output == "{\"ura\":{\"family\":\"singer\",\"q\":25,\"target_aspect\":1.4}}\n");
}

TEST_CASE("lwir-ura: --print-value and --print-base answer from the resolved config", "[cli]") {
  // make reads a config's values through these (pipelines/study.sh), never by sed: defaults
  // applied, the `extends` chain resolved, a list an element a line.
  test::ScratchDirectory scratch("cli-print-value");
  test::write_text(scratch / "base.json",
                   R"({"mtf_compare": {"runs": ["a.json", "b c.json"], "artifacts_root": "r"}})");
  test::write_text(scratch / "study.json",
                   R"({"extends": "base.json", "mtf_compare": {"large_angle_deg": 20}})");
  const auto ask = [&](const std::string& file, const std::string& option) {
    return test::run_command(test::stage_binary("ura") + " --config " + (scratch / file).string() +
                             " " + option);
  };
  CHECK(ask("study.json", "--print-value mtf_compare.artifacts_root").output == "r\n");
  CHECK(ask("study.json", "--print-value mtf_compare.runs").output == "a.json\nb c.json\n");
  CHECK(ask("study.json", "--print-value mtf_compare.large_angle_deg").output == "20.0\n");
  // A default the file does not give; an absent key prints nothing.
  CHECK(ask("study.json", "--print-value mtf_compare.uniformity_max_over_min").output == "1.5\n");
  const auto absent = ask("study.json", "--print-value mtf_compare.mtf");
  CHECK(absent.exit_code == 0);
  CHECK(absent.output.empty());
  CHECK(ask("study.json", "--print-base").output == (scratch / "base.json").string() + "\n");
  CHECK(ask("base.json", "--print-base").output.empty());
  // A newline would split one path into two lines for the reader: refused, naming the key.
  test::write_text(scratch / "newline.json", R"({"mtf_compare": {"runs": ["a\nb.json"]}})");
  const auto refused = ask("newline.json", "--print-value mtf_compare.runs");
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Contains("mtf_compare.runs") && Contains("control character"));
}

TEST_CASE(
    "lwir-<stage> --print-dag: the make rules of the main pipeline, from each stage's own "
    "declaration",
    "[cli]") {
  const auto dag = test::run_command(test::stage_binary("tikhonov") + " --print-dag");
  REQUIRE(dag.exit_code == 0);
  CHECK(dag.output == test::run_command(test::stage_binary("ura") + " --print-dag").output);
  std::size_t rules = 0;
  for (std::size_t at = dag.output.find("$(eval"); at != std::string::npos;
       at = dag.output.find("$(eval", at + 1))
    ++rules;
  CHECK(rules == 10);
  // Each rule agrees with what that stage says of itself.
  for (const char* stage : {"bfgs-fit", "reconstruct", "mtf"}) {
    const auto described =
        nlohmann::json::parse(test::run_command(test::stage_binary(stage) + " --describe").output);
    std::string inputs;
    for (const auto& input : described["inputs"]) {
      if (!inputs.empty()) inputs += ' ';
      inputs += input.get<std::string>();
    }
    CHECK_THAT(dag.output, Contains(fmt::format("$(eval $(call lwir_stage,{},{},{}))", stage,
                                                inputs, described["artifact"].get<std::string>())));
  }
}

TEST_CASE("lwir-ura: the paper config gives the 127 x 91 pattern with 108 open cells", "[cli]") {
  test::ScratchDirectory scratch("cli-paper");
  const auto result = run_ura(scratch, R"({"ura": {"q": 107, "width": 127, "height": 91}})");
  REQUIRE(result.exit_code == 0);
  const auto path = (scratch / "artifacts" / "ura.h5").string();
  const std::string slice = R"({"ura":{"family":"singer","height":91,"q":107,"width":127}})";
  const auto input = io::open_input_artifact(path, "ura", "ura/1", sha256_hex(slice), slice);
  const auto aperture = ura::read_ura_artifact(input);
  CHECK(aperture.width == 127);
  CHECK(aperture.height == 91);
  CHECK(aperture.open_cells() == 108);
  CHECK(input.read<std::uint8_t>("/mosaic", {181, 253}).size() == 181u * 253u);
  CHECK(input.file().int_attribute("/", "lambda") == 1);
  CHECK(ura::decoder_error(aperture) < 1e-12);
  CHECK(std::filesystem::exists(scratch / "artifacts" / "ura_mosaic.png"));
}

TEST_CASE("lwir-ura: MURA 37 x 37", "[cli]") {
  test::ScratchDirectory scratch("cli-mura");
  REQUIRE(run_ura(scratch, R"({"ura": {"family": "mura", "mura_order": 37}})").exit_code == 0);
  const auto file = io::Hdf5File::open_read_only((scratch / "artifacts" / "ura.h5").string());
  CHECK(file.shape("/pattern") == io::Shape{37, 37});
  CHECK(file.int_attribute("/", "open_cells") == (37 * 37 - 1) / 2);
}

TEST_CASE("lwir-ura: a runtime failure exits 1 and names the path", "[cli]") {
  test::ScratchDirectory scratch("cli-runtime");
  test::write_text(scratch / "blocker", "a file where the artifact directory should be");
  const auto config = scratch / "run.json";
  test::write_text(config, R"({"ura": {"q": 7}})");
  const auto result = test::run_command(test::stage_binary("ura") + " --config " + config.string() +
                                        " --artifacts " + (scratch / "blocker" / "sub").string());
  CHECK(result.exit_code == 1);
  CHECK_THAT(result.output, Contains("blocker"));
}

TEST_CASE("lwir-fzp-mask: designs the demo mask and refuses a stale ura.h5", "[cli]") {
  test::ScratchDirectory scratch("cli-mask");
  const std::string geometry = R"("geometry": {"mask_distance_um": 765}, "mask": {"kind": "fzp"})";
  const auto config = scratch / "run.json";
  const auto run = [&](const std::string& stage) {
    return test::run_command(test::stage_binary(stage) + " --config " + config.string() +
                             " --artifacts " + (scratch / "artifacts").string());
  };
  test::write_text(config, R"({"ura": {"q": 25, "target_aspect": 1.4}, )" + geometry + "}");
  const auto missing = run("fzp-mask");
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.output, Contains("ura.h5: missing"));

  REQUIRE(run("ura").exit_code == 0);
  const auto made = run("fzp-mask");
  REQUIRE(made.exit_code == 0);
  const auto file = io::Hdf5File::open_read_only((scratch / "artifacts" / "mask.h5").string());
  CHECK(file.shape("/transmission") == io::Shape{2091, 3111});  // 41 x 61 cells of 51 um
  CHECK(file.string_attribute("/", "kind") == "fzp");
  CHECK(file.double_attribute("/", "horizontal_fov_deg") == Approx(90.0).margin(0.1));
  const auto aperture = ura::singer_ura(25, 31, 21);
  std::size_t open_cells = 0;
  for (auto cell : ura::mosaic(aperture)) open_cells += cell;
  CHECK(file.shape("/elements/axis") == io::Shape{open_cells, 3});
  CHECK_THAT(file.string_attribute("/", "inputs"), Contains("ura.h5"));
  for (const char* name : {"mask.gds", "mask_preview.png", "mask_zoom.png"})
    CHECK(std::filesystem::exists(scratch / "artifacts" / name));
  CHECK_THAT(made.output, Contains("verified by reading back"));

  // The pattern changes in the config but ura.h5 is not rebuilt: the mask stage must refuse it.
  test::write_text(config, R"({"ura": {"q": 16, "target_aspect": 1.4}, )" + geometry + "}");
  const auto stale = run("fzp-mask");
  CHECK(stale.exit_code == 1);
  CHECK_THAT(stale.output, Contains("made from a different config") && Contains("rerun stage ura"));
}
