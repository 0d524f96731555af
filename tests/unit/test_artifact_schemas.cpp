// The typed artifact schemas: every writer's output read back by its reader to the same values,
// and the size checks and JSON-table checks that name the file and what is wrong.
#include <catch2/catch.hpp>

#include "common/bolometer/nuc_artifact.h"
#include "common/core/errors.h"
#include "common/io/artifact.h"
#include "common/io/hdf5_file.h"
#include "common/recon/fstar_artifact.h"
#include "common/recon/image_scores_io.h"
#include "common/recon/ustar_artifact.h"
#include "common/schemas/kaist_artifacts.h"
#include "common/schemas/mtf_artifact.h"
#include "common/schemas/reconstruct_artifact.h"
#include "common/schemas/sensor_artifact.h"
#include "common/schemas/table_artifacts.h"
#include "test_helpers.h"

using namespace lwir;
using Catch::Matchers::Contains;

namespace {

io::Provenance provenance_of(const std::string& stage) {
  return io::Provenance{stage, "1", stage + "/1", "configs/x.json", "{}", "slice-sha", {}, {}};
}

io::InputArtifact reopen(const std::filesystem::path& path, const std::string& stage) {
  return io::open_input_artifact(path.string(), stage, stage + "/1", "slice-sha", "{}");
}

std::vector<float> ramp(std::size_t size, float start) {
  std::vector<float> values(size);
  for (std::size_t k = 0; k < size; ++k) values[k] = start + 0.25f * float(k);
  return values;
}

}  // namespace

TEST_CASE("sensor.h5: the binned images and the raw frames read back as written", "[schema]") {
  test::ScratchDirectory scratch("schema-sensor");
  schemas::SensorArtifact written;
  written.cells_x = 3;
  written.cells_y = 2;
  written.scene_names = {"bars", "kaist/set00/V000/I00001"};
  written.truth = ramp(12, 1);
  written.sensor = ramp(12, -2);
  written.noise_sigma = 0.125;
  written.full_scale = 90.5;
  schemas::RawSensorFrames raw;
  raw.layout.raw_width = 8;
  raw.layout.raw_height = 5;
  raw.layout.binning = 2;
  raw.layout.cells_x = 3;
  raw.layout.cells_y = 2;
  raw.layout.crop_x_px = 1;
  raw.layout.crop_y_px = 0;
  raw.flat_frames = 3;
  raw.raw = ramp(2 * 40, 0);
  raw.flat_cold = ramp(3 * 40, 5);
  raw.flat_hot = ramp(3 * 40, 50);
  raw.gain = ramp(40, 0.5f);
  raw.offset = ramp(40, -0.5f);
  written.raw = raw;
  const auto path = scratch / "sensor.h5";
  schemas::write_sensor_artifact(path.string(), written, provenance_of("sensor-sim"));

  const auto read = schemas::read_sensor_artifact(reopen(path, "sensor-sim"));
  CHECK(read.cells_x == 3);
  CHECK(read.cells_y == 2);
  CHECK(read.scene_names == written.scene_names);
  CHECK(read.truth == written.truth);
  CHECK(read.sensor == written.sensor);
  CHECK(read.noise_sigma == 0.125);
  CHECK(read.full_scale == 90.5);
  REQUIRE(read.raw);
  CHECK(read.raw->layout.raw_width == 8);
  CHECK(read.raw->layout.raw_height == 5);
  CHECK(read.raw->layout.binning == 2);
  CHECK(read.raw->layout.crop_x_px == 1);
  CHECK(read.raw->layout.crop_y_px == 0);
  CHECK(read.raw->layout.cells_x == 3);
  CHECK(read.raw->layout.cells_y == 2);
  CHECK(read.raw->flat_frames == 3);
  CHECK(read.raw->raw == raw.raw);
  CHECK(read.raw->flat_cold == raw.flat_cold);
  CHECK(read.raw->flat_hot == raw.flat_hot);
  CHECK(read.raw->gain == raw.gain);
  CHECK(read.raw->offset == raw.offset);

  // Without raw frames the file has none, and the reader says so.
  written.raw.reset();
  const auto binned = scratch / "binned.h5";
  schemas::write_sensor_artifact(binned.string(), written, provenance_of("sensor-sim"));
  CHECK_FALSE(schemas::read_sensor_artifact(reopen(binned, "sensor-sim")).raw);

  // A size that does not fit the grid is refused before anything is written.
  written.sensor.pop_back();
  const auto bad = scratch / "bad.h5";
  CHECK_THROWS_WITH(
      schemas::write_sensor_artifact(bad.string(), written, provenance_of("sensor-sim")),
      Contains("bad.h5") && Contains("/sensor holds 11 values, expected 12"));
  CHECK_FALSE(std::filesystem::exists(bad));

  // A scene list that is empty or holds other than names is refused by the reader.
  for (const char* scenes : {"[]", "[\"bars\", 3]"}) {
    const auto path_names = scratch / "names.h5";
    io::ArtifactWriter writer(path_names.string(), provenance_of("sensor-sim"));
    writer.write("/truth", ramp(6, 0), {1, 2, 3});
    writer.write("/sensor", ramp(6, 0), {1, 2, 3});
    writer.file().set_attribute("/", "scenes", std::string(scenes));
    writer.file().set_attribute("/", "cells_x", std::int64_t(3));
    writer.file().set_attribute("/", "cells_y", std::int64_t(2));
    writer.file().set_attribute("/", "noise_sigma", 0.1);
    writer.file().set_attribute("/", "full_scale", 1.0);
    writer.commit();
    CAPTURE(scenes);
    CHECK_THROWS_WITH(schemas::read_sensor_artifact(reopen(path_names, "sensor-sim")),
                      Contains("names.h5: attribute 'scenes'"));
  }
}

TEST_CASE("Fstar.h5: F* and its attribute table read back as written", "[schema]") {
  test::ScratchDirectory scratch("schema-fstar");
  recon::FstarArtifact written;
  written.cells_x = 3;
  written.cells_y = 2;
  written.fstar = ramp(36, -1);
  written.singular_values = {6, 5, 4, 3, 2, 1};
  written.sweep.mu = {0.1, 1};
  written.sweep.error = {0.5, 0.4};
  written.sweep.gcv = {2, 3};
  written.mu_choice = "error";
  written.mu = 1;
  written.mu_relative = 1.0 / 36;
  written.mu_by_error = 1;
  written.mu_by_gcv = 0.1;
  written.condition_number = 6;
  written.regularised_condition_number = 2.5;
  written.full_scale_signal = 123.5;
  written.noise_sigma = 0.25;
  const auto path = scratch / "Fstar.h5";
  recon::write_fstar_artifact(path.string(), written, provenance_of("tikhonov"));
  const auto read = recon::read_fstar_artifact(reopen(path, "tikhonov"), 3, 2);
  CHECK(read.fstar == written.fstar);
  CHECK(read.singular_values == written.singular_values);
  CHECK(read.sweep.gcv == written.sweep.gcv);
  CHECK(read.mu_choice == "error");
  CHECK(read.mu_relative == written.mu_relative);
  CHECK(read.regularised_condition_number == 2.5);
  CHECK(read.full_scale_signal == 123.5);
  CHECK(read.noise_sigma == 0.25);
  CHECK(read.cells_x == 3);
  // The attributes keep their names and kinds (older readers and the report read them so).
  const auto file = io::Hdf5File::open_read_only(path.string());
  CHECK(file.int_attribute("/", "cells_y") == 2);
  CHECK(file.double_attribute("/", "mu_by_gcv") == 0.1);
  CHECK_THROWS_WITH(recon::read_fstar_artifact(reopen(path, "tikhonov"), 4, 2),
                    Contains("Fstar.h5: F* is for a 3x2 grid, expected 4x2"));
}

TEST_CASE("ustar.h5: the model, F 1 and the fit's attribute table read back as written",
          "[schema]") {
  test::ScratchDirectory scratch("schema-ustar");
  recon::UstarModel model;
  model.width = 3;
  model.height = 2;
  model.terms = 1;
  model.decoder = {1, 0, -1, 0.5, 0.25, 2};
  model.alpha = {1, 2, 3, 4, 5, 6};
  model.beta = {6, 5, 4, 3, 2, 1};
  model.u = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  model.v = {-1, -2, -3, -4, -5, -6};
  recon::UstarFitReport report;
  report.iterations = 17;
  report.evaluations = 23;
  report.seconds = 1.5;
  report.initial_objective = 9;
  report.objective = 0.75;
  report.relative_error = 0.125;
  report.flat_field_error = 0.0625;
  report.objective_history = {9, 2, 0.75};
  recon::QualityReport quality;
  quality.scenes = {{"bars", {}}, {"lace", {}}};
  for (auto* method : {&quality.decoder, &quality.ustar, &quality.fstar}) {
    method->scores.resize(2);
    method->scores[1].psnr_range_db = 21.5;
    method->seconds_per_frame = 1e-4;
  }
  quality.decoder_gain = 0.875;
  recon::UstarConfig config;
  config.flat_field_weight = 0.5;
  const std::vector<float> flat = ramp(6, 1);
  const auto path = scratch / "ustar.h5";
  recon::write_ustar_artifact(path.string(), model, report, quality, config, flat,
                              nlohmann::json{{"raw_netd_k", 0.02}}, provenance_of("bfgs-fit"));
  const auto input = reopen(path, "bfgs-fit");
  const auto read = recon::read_ustar_model(input);
  CHECK(read.decoder == model.decoder);
  CHECK(read.alpha == model.alpha);
  CHECK(read.v == model.v);
  CHECK(recon::read_flat_response(input) == flat);
  const auto summary = recon::read_ustar_summary(input);
  CHECK(summary.cells_x == 3);
  CHECK(summary.iterations == 17);
  CHECK(summary.evaluations == 23);
  CHECK(summary.objective == 0.75);
  CHECK(summary.flat_field_weight == 0.5);
  CHECK(summary.decoder_flat_gain == 0.875);
  CHECK(summary.stop_reason == "converged or iteration cap");
  CHECK(summary.fit_objective == recon::ustar_objective_description(config));
  CHECK(summary.scenes == std::vector<std::string>{"bars", "lace"});
  CHECK(summary.scores.size() == 6);
  CHECK(summary.scores[3].psnr_range_db == 21.5);  // U*, the lace
  CHECK(summary.noise_figures.at("raw_netd_k") == 0.02);
  // The attributes keep their names and kinds (older readers and the report read them so).
  const auto file = io::Hdf5File::open_read_only(path.string());
  CHECK(file.int_attribute("/", "terms") == 1);
  CHECK(file.int_attribute("/", "decoder_fitted") == (config.fit_decoder ? 1 : 0));
  CHECK(file.double_attribute("/", "relative_error") == 0.125);
}

TEST_CASE("nuc.h5 and reconstruct.h5 read back as written", "[schema]") {
  test::ScratchDirectory scratch("schema-reconstruct");
  bolometer::NucArtifact nuc;
  nuc.nuc.width = 4;
  nuc.nuc.height = 2;
  nuc.nuc.cold_level = 1.5;
  nuc.nuc.hot_level = 9;
  nuc.nuc.gain = ramp(8, 1);
  nuc.nuc.offset = ramp(8, -1);
  nuc.nuc.bad = {0, 0, 1, 0, 0, 0, 0, 1};
  nuc.cold_frames = "sensor.h5:/flat_cold";
  nuc.hot_frames = "flats/hot/*.exr";
  nuc.binning = 3;
  const auto nuc_path = scratch / "nuc.h5";
  bolometer::write_nuc_artifact(nuc_path.string(), nuc, provenance_of("reconstruct"));
  const auto nuc_read = bolometer::read_nuc_artifact(reopen(nuc_path, "reconstruct"));
  CHECK(nuc_read.nuc.width == 4);
  CHECK(nuc_read.nuc.height == 2);
  CHECK(nuc_read.nuc.gain == nuc.nuc.gain);
  CHECK(nuc_read.nuc.offset == nuc.nuc.offset);
  CHECK(nuc_read.nuc.bad == nuc.nuc.bad);
  CHECK(nuc_read.nuc.bad_count() == 2);
  CHECK(nuc_read.nuc.cold_level == 1.5);
  CHECK(nuc_read.nuc.hot_level == 9);
  CHECK(nuc_read.cold_frames == nuc.cold_frames);
  CHECK(nuc_read.hot_frames == nuc.hot_frames);
  CHECK(nuc_read.binning == 3);
  nuc.nuc.bad.pop_back();
  CHECK_THROWS_WITH(
      bolometer::write_nuc_artifact((scratch / "x.h5").string(), nuc, provenance_of("reconstruct")),
      Contains("/bad holds 7 values, expected 4x2"));

  schemas::ReconstructArtifact manifest;
  manifest.method = "ustar";
  manifest.input = "artifacts/demo/sensor.h5:/raw";
  manifest.input_kind = "raw";
  manifest.input_sha256["artifacts/demo/sensor.h5"] = "ab12";
  manifest.outputs.push_back("sensor_raw.h5");
  manifest.frames = 3;
  manifest.skipped = 1;
  manifest.seconds_reconstructing = 0.5;
  manifest.frames_per_second = 6;
  manifest.nuc_bad_pixels = 2;
  manifest.scores = {
      {20.5, 0.75, 26.5, 0.8, 0.9}, {21.25, 0.5, 22, 0.625, 0.5}, {19, 0.25, 30, 0.875, 0.75}};
  const auto path = scratch / "reconstruct.h5";
  schemas::write_reconstruct_artifact(path.string(), manifest, provenance_of("reconstruct"));
  const auto read = schemas::read_reconstruct_artifact(reopen(path, "reconstruct"));
  CHECK(read.method == "ustar");
  CHECK(read.input == manifest.input);
  CHECK(read.input_kind == "raw");
  CHECK(read.input_sha256 == manifest.input_sha256);
  CHECK(read.outputs == manifest.outputs);
  CHECK(read.frames == 3);
  CHECK(read.skipped == 1);
  CHECK(read.seconds_reconstructing == 0.5);
  CHECK(read.frames_per_second == 6);
  REQUIRE(read.nuc_bad_pixels);
  CHECK(*read.nuc_bad_pixels == 2);
  REQUIRE(read.scores.size() == 3);
  CHECK(read.scores[1].psnr_range_db == 21.25);
  CHECK(read.scores[1].ssim_range == 0.5);
  CHECK(read.scores[2].psnr_peak1_db == 30);
  CHECK(read.scores[2].ssim_peak1 == 0.875);
  CHECK(read.scores[1].cw_ssim == 0.5);
  {
    // Scores written before CW-SSIM was scored: the other four read, CW-SSIM NaN.
    io::ArtifactWriter writer((scratch / "legacy.h5").string(), provenance_of("bfgs-fit"));
    for (const char* name : {"psnr_range_db", "ssim_range", "psnr_peak1_db", "ssim_peak1"})
      writer.write(std::string("/quality/") + name, std::vector<double>{1, 2}, io::Shape{2});
    writer.commit();
    const auto legacy =
        recon::read_image_scores(reopen(scratch / "legacy.h5", "bfgs-fit"), "/quality/", {2});
    REQUIRE(legacy.size() == 2);
    CHECK(legacy[1].ssim_peak1 == 2);
    CHECK(std::isnan(legacy[0].cw_ssim));
    CHECK(std::isnan(legacy[1].cw_ssim));
  }
  manifest.scores.pop_back();
  CHECK_THROWS_WITH(schemas::write_reconstruct_artifact((scratch / "r.h5").string(), manifest,
                                                        provenance_of("reconstruct")),
                    Contains("r.h5: 2 scored frames for 3 frames"));

  const auto stack_path = scratch / "sensor_raw.h5";
  schemas::write_scene_stack(stack_path.string(), {3, 2, ramp(12, 0), {0, 2}},
                             provenance_of("reconstruct"));
  const auto stack = io::Hdf5File::open_read_only(stack_path.string());
  CHECK(stack.read<float>("/scene").shape == io::Shape{2, 2, 3});
  CHECK(stack.read<float>("/scene").data == ramp(12, 0));
  CHECK(stack.read<std::int64_t>("/frame_index").data == std::vector<std::int64_t>{0, 2});

  CHECK_THROWS_WITH(
      schemas::write_scene_stack((scratch / "s.h5").string(), {3, 2, ramp(11, 0), {0, 2}},
                                 provenance_of("reconstruct")),
      Contains("11 scene values for 2 frames of 3x2 cells"));
}

TEST_CASE("JSON-table artifacts: written and read, and a bad table named", "[schema]") {
  test::ScratchDirectory scratch("schema-tables");
  const nlohmann::json table = {{"target_cells", {24, 18}},
                                {"offset_um", {{"values", {25, 50}}, {"cw_ssim", {0.99, 0.95}}}}};
  const auto path = scratch / "misalignment.h5";
  schemas::write_misalignment_artifact(path.string(), table, provenance_of("misalignment"));
  CHECK(schemas::read_misalignment_table(reopen(path, "misalignment")) == table);

  schemas::MtfArtifact mtf{{{"design", "fzp"},
                            {"cells", {3, 2}},
                            {"noise_sigma", 0.1},
                            {"points", nlohmann::json::array()}},
                           ramp(12, 0),
                           2,
                           3,
                           2};
  const auto mtf_path = scratch / "mtf.h5";
  schemas::write_mtf_artifact(mtf_path.string(), mtf, provenance_of("mtf"));
  const auto mtf_input = reopen(mtf_path, "mtf");
  CHECK(schemas::read_mtf_table(mtf_input) == mtf.table);
  CHECK(mtf_input.read<float>("/reconstructions", {2, 2, 3}).data == mtf.reconstructions);
  CHECK(mtf_input.file().string_attribute("/", "design") == "fzp");
  auto unnamed = mtf;
  unnamed.table.erase("design");
  CHECK_THROWS_WITH(
      schemas::write_mtf_artifact((scratch / "u.h5").string(), unnamed, provenance_of("mtf")),
      Contains("u.h5: the table names no design"));
  mtf.reconstructions.pop_back();
  CHECK_THROWS_WITH(
      schemas::write_mtf_artifact((scratch / "m.h5").string(), mtf, provenance_of("mtf")),
      Contains("11 reconstruction values for 2 points of 3x2 cells"));

  // A table without a key its reader needs, a table that is not JSON, and one that is no object.
  const auto write_raw = [&](const std::string& name, const std::string& text) {
    io::ArtifactWriter writer((scratch / name).string(), provenance_of("misalignment"));
    writer.file().set_attribute("/", "table", text);
    writer.commit();
    return reopen(scratch / name, "misalignment");
  };
  CHECK_THROWS_WITH(schemas::read_misalignment_table(write_raw("a.h5", R"({"offset_um": {}})")),
                    Contains("a.h5: attribute 'table' lacks key 'target_cells'"));
  CHECK_THROWS_WITH(schemas::read_misalignment_table(write_raw("b.h5", "{not json")),
                    Contains("b.h5: attribute 'table' is not JSON"));
  CHECK_THROWS_WITH(schemas::read_misalignment_table(write_raw("c.h5", "[1, 2]")),
                    Contains("c.h5: attribute 'table' is not a JSON object"));
  CHECK_THROWS_WITH(io::read_json_attribute(reopen(scratch / "c.h5", "misalignment"), "other", {}),
                    Contains("c.h5: has no attribute 'other'"));

  // The study tables: designs and claims.
  const nlohmann::json study = {{"designs", nlohmann::json::array()},
                                {"claims", nlohmann::json::array()}};
  schemas::write_design_study_artifact((scratch / "design_study.h5").string(), study,
                                       provenance_of("design-study"));
  CHECK(schemas::read_design_study_table(reopen(scratch / "design_study.h5", "design-study")) ==
        study);
  schemas::write_mtf_compare_artifact((scratch / "mtf_study.h5").string(), {{"designs", {}}},
                                      provenance_of("mtf-compare"));
  CHECK_THROWS_WITH(
      schemas::read_mtf_compare_table(reopen(scratch / "mtf_study.h5", "mtf-compare")),
      Contains("lacks key 'claims'"));

  // The KAIST manifests.
  const auto sample_path = scratch / "kaist_sample.h5";
  schemas::write_kaist_sample_artifact(sample_path.string(), {"artifacts/x/kaist-sample", 9, 14, 2},
                                       provenance_of("kaist-sample"));
  const auto sample = schemas::read_kaist_sample_artifact(reopen(sample_path, "kaist-sample"));
  CHECK(sample.root == "artifacts/x/kaist-sample");
  CHECK(sample.frames == 9);
  CHECK(sample.persons == 14);
  CHECK(sample.ignore_regions == 2);
  const nlohmann::json manifest = {{"cells", {31, 21}},
                                   {"noise_sigma", 0.17},
                                   {"splits", {{"train", {{"frames", 4}}}}},
                                   {"state", "complete"}};
  const auto synth_path = scratch / "kaist_synth.h5";
  schemas::write_kaist_synth_artifact(synth_path.string(), manifest, "out/dataset",
                                      provenance_of("kaist-synth"));
  const auto synth = reopen(synth_path, "kaist-synth");
  CHECK(schemas::read_kaist_synth_manifest(synth) == manifest);
  CHECK(synth.file().string_attribute("/", "dataset_dir") == "out/dataset");
}
