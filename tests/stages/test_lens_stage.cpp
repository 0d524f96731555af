// The Fresnel-lens camera through the stages (issue 26): the small lens camera of
// configs/studies/lens.json up to its whole F, the MTF of its direct decoder by `mtf` on that F
// and by `lens-mtf` from a few columns, the lens maker's files, `reconstruct` with the direct
// decoder, and the refusals (a lens over a coded aperture, direct decoding of a coded camera).
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_helpers.h"

using namespace lwir;
using Catch::Matchers::Contains;

namespace {

// The stage runs of a lens camera, each required to succeed.
struct LensRun : test::StageRun {
  LensRun() : test::StageRun("lens", "lens.json") {}
  void run(const std::string& stage) const {
    const auto result = test::StageRun::run(stage);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
  }
};

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

nlohmann::json lens_config() {
  std::ifstream in(std::string(LWIR_SOURCE_DIR) + "/configs/studies/lens.json");
  auto config = nlohmann::json::parse(in);
  config["sensor_sim"] =
      test::json_members(R"("test_scenes": 4, "kaist_root": "", "flat_frames": 4)");
  config["flat_field"] = test::json_members(R"("cold_level": 1, "hot_level": 10)");
  config["reconstruct"] = test::json_members(R"("input_kind": "raw", "method": "direct")");
  return config;
}

}  // namespace

TEST_CASE(
    "lens camera: the MTF from columns equals mtf's on the whole F, the lens files, "
    "direct reconstruction",
    "[stage][lens]") {
  LensRun lens;
  test::write_text(lens.config, lens_config().dump(2));
  for (const char* stage : {"ura", "fzp-mask", "kirchhoff-sim", "tikhonov", "bfgs-fit", "mtf",
                            "lens-mtf", "sensor-sim", "reconstruct"})
    lens.run(stage);

  // What a lens maker takes: the prescription and the sag table (f/2, a whole lens, 300 um).
  const auto prescription = read_json(lens.artifacts / "lens_prescription.json");
  CHECK(prescription.at("f_number").get<double>() == Approx(2.0));
  CHECK(prescription.at("grooves").get<int>() == 0);
  CHECK(prescription.at("surface_radius_um").get<double>() == Approx(1200 * 0.54));
  std::ifstream profile(lens.artifacts / "lens_profile.csv");
  std::string line;
  int rows = -1;  // the header
  while (std::getline(profile, line)) ++rows;
  CHECK(rows == 301);  // radius 0 to 300 um at the raster pitch
  CHECK_FALSE(std::filesystem::exists(lens.artifacts / "mask.gds"));

  // The same points, the same MTF50 within 2.5 % (docs/studies.md, "The Fresnel-lens camera").
  const auto whole = read_json(lens.artifacts / "mtf.json");
  const auto columns = read_json(lens.artifacts / "lens_mtf.json");
  CHECK(whole.at("decoders") == nlohmann::json::array({"direct"}));
  CHECK(columns.at("decoders") == nlohmann::json::array({"direct"}));
  REQUIRE(whole.at("points").size() == columns.at("points").size());
  int measured = 0;
  for (std::size_t k = 0; k < whole.at("points").size(); ++k) {
    const auto& a = whole.at("points")[k];
    const auto& b = columns.at("points")[k];
    INFO(a.at("direction") << " " << a.at("angle_deg") << " deg: " << a.at("status") << " "
                           << a.at("mtf50_cycles_per_cell") << " / " << b.at("status") << " "
                           << b.at("mtf50_cycles_per_cell"));
    REQUIRE(a.at("status") == b.at("status"));
    if (a.at("status") != "measured") continue;
    ++measured;
    CHECK(b.at("mtf50_cycles_per_cell").get<double>() ==
          Approx(a.at("mtf50_cycles_per_cell").get<double>()).epsilon(0.025));
  }
  CHECK(measured >= 5);
  CHECK(std::filesystem::exists(lens.artifacts / "reconstruct.h5"));

  // Edges in kelvin (a 5 K and a 1 K edge on 293 K): both paths measure each edge in turn, and
  // on this linear camera the 5 K edge's MTF50 is the scene-level edge's within the noise.
  auto kelvin = lens_config();
  kelvin["mtf"]["edge_contrasts_k"] = {5, 1};
  kelvin["mtf"].erase("cold_level");
  kelvin["mtf"].erase("hot_level");
  test::write_text(lens.config, kelvin.dump(2));
  lens.run("mtf");
  lens.run("lens-mtf");
  const auto whole_k = read_json(lens.artifacts / "mtf.json");
  const auto columns_k = read_json(lens.artifacts / "lens_mtf.json");
  const std::size_t points = whole.at("points").size();
  REQUIRE(whole_k.at("points").size() == 2 * points);
  REQUIRE(columns_k.at("points").size() == 2 * points);
  int measured_5k = 0;
  for (std::size_t k = 0; k < 2 * points; ++k) {
    const auto& a = whole_k.at("points")[k];
    const auto& b = columns_k.at("points")[k];
    const double contrast = k < points ? 5.0 : 1.0;
    CHECK(a.at("edge_contrast_k").get<double>() == contrast);
    CHECK(b.at("edge_contrast_k").get<double>() == contrast);
    CHECK(a.at("edge_levels")[0].get<double>() == Approx(0).margin(1e-12));
    CHECK(a.at("edge_levels")[1] == b.at("edge_levels")[1]);
    REQUIRE(a.at("status") == b.at("status"));
    if (k >= points || a.at("status") != "measured") continue;
    ++measured_5k;
    const auto& scene_level = whole.at("points")[k];
    INFO(a.at("direction") << " " << a.at("angle_deg") << " deg");
    CHECK(b.at("mtf50_cycles_per_cell").get<double>() ==
          Approx(a.at("mtf50_cycles_per_cell").get<double>()).epsilon(0.025));
    if (scene_level.at("status") == "measured")
      CHECK(a.at("mtf50_cycles_per_cell").get<double>() ==
            Approx(scene_level.at("mtf50_cycles_per_cell").get<double>()).epsilon(0.1));
  }
  CHECK(measured_5k >= 5);
  // The NETD beside the MTF: the whole F's direct decoder over 64 draws (3 x 3 cells: 4 % std
  // error) against sigma over the on-axis column's sum from the columns.
  const double whole_netd = whole_k.at("netd_k").at("direct").at("centre_k").get<double>();
  const double columns_netd = columns_k.at("netd_k").at("direct").at("centre_k").get<double>();
  CHECK(columns_netd > 0);
  CHECK(whole_netd == Approx(columns_netd).epsilon(0.15));
  // The 5 K edge is a little under a quarter of the 20 K scene unit (band radiance is convex).
  const double hot_5k = whole_k.at("points")[0].at("edge_levels")[1].get<double>();
  CHECK(hot_5k > 0.2);
  CHECK(hot_5k < 0.25);

  // Under the sensor's own noise the lens camera's NETD stands beside an ideal f/2 lens's on
  // the same cells (the datasheet scaled by (1 + 4 N^2) / (1 + 4 N_ref^2), the closed form
  // pi A L / (1 + 4 N^2)): their ratio is one over this HDPE lens's transmission, its absorption
  // through 100-115 um (2.1 /cm: 0.977) against the thin element's 2.2 % more light than the
  // flat pupil's (test_phase_elements.cpp), so 1 within 3 % (measured 0.982).
  auto netd = kelvin;
  netd["noise"] = test::json_members(R"("model": "netd", "seed": 1)");
  test::write_text(lens.config, netd.dump(2));
  lens.run("lens-mtf");
  const auto columns_netd_run = read_json(lens.artifacts / "lens_mtf.json");
  INFO(columns_netd_run.dump(1).substr(0, 2000));
  REQUIRE(columns_netd_run.contains("ideal_lens"));
  CHECK(columns_netd_run.at("ideal_lens").at("f_number").get<double>() == Approx(2.0));
  const double ratio = columns_netd_run.at("netd_k").at("direct").at("centre_k").get<double>() /
                       columns_netd_run.at("ideal_lens").at("netd_k").get<double>();
  CHECK(ratio == Approx(1.0).epsilon(0.03));
  lens.run("report");
  const auto html = test::read_text(lens.artifacts / "report" / "index.html");
  INFO(html.substr(std::min(html.size(), html.find("MTF against incidence angle")), 3000));
  CHECK_THAT(html, Contains("from columns of F (lens-mtf)") &&
                       Contains("an ideal f/2 lens of transmission 1"));
}

TEST_CASE(
    "lens camera: a lens over a coded aperture and direct decoding of a coded camera are "
    "refused",
    "[stage][lens]") {
  LensRun coded;
  auto config = test::tiny_camera_config();
  config["mask"] = lens_config()["mask"];
  test::write_text(coded.config, config.dump(2));
  auto refused = test::run_command(coded.command("ura"));
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Contains("fresnel-lens needs \"single\""));

  config = test::tiny_camera_config();
  config["mtf"] = test::json_members(R"("decoders": ["direct"], "angles_deg": [0], "repeats": 1)");
  test::write_text(coded.config, config.dump(2));
  for (const char* stage : {"ura", "fzp-mask", "kirchhoff-sim", "tikhonov", "bfgs-fit"})
    coded.run(stage);
  refused = test::run_command(coded.command("mtf"));
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Contains("mtf.decoders: \"direct\""));
  refused = test::run_command(coded.command("lens-mtf"));
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Contains("one aperture"));
}

TEST_CASE(
    "mtf-compare with mtf_compare.mtf measures each camera itself: U* and F* of a "
    "coded camera, the lens camera from columns, the claims per decoder",
    "[stage][lens][mtf]") {
  test::ScratchDirectory scratch{"fig7"};
  const auto root = scratch / "runs";
  auto coded = test::tiny_camera_config();
  test::write_text(scratch / "coded.json", coded.dump(2));
  test::write_text(scratch / "lens.json", lens_config().dump(2));
  const auto stage = [&](const std::string& name, const std::string& run) {
    const auto result =
        test::run_command(test::stage_binary(name) + " --config " + (scratch / run).string() +
                          ".json --artifacts " + (root / run).string());
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
  };
  for (const char* name : {"ura", "fzp-mask", "kirchhoff-sim", "tikhonov", "bfgs-fit"})
    stage(name, "coded");
  for (const char* name : {"ura", "fzp-mask", "lens-mtf"}) stage(name, "lens");

  nlohmann::json study = {
      {"mtf_compare",
       {{"runs", {(scratch / "coded.json").string(), (scratch / "lens.json").string()}},
        {"artifacts_root", root.string()},
        {"mtf", lens_config()["mtf"]}}}};
  study["mtf_compare"]["mtf"]["decoders"] = {"ustar", "fstar"};
  test::write_text(scratch / "study.json", study.dump(2));
  const auto result = test::run_command(test::stage_binary("mtf-compare") + " --config " +
                                        (scratch / "study.json").string() + " --artifacts " +
                                        (scratch / "study").string());
  INFO(result.output);
  REQUIRE(result.exit_code == 0);
  const auto table = read_json(scratch / "study" / "mtf_study.json");
  std::vector<std::string> designs;
  for (const auto& design : table.at("designs"))
    designs.push_back(design.at("decoder").get<std::string>() + " " +
                      design.at("run").get<std::string>());
  CHECK(designs == std::vector<std::string>{"ustar coded", "fstar coded", "direct lens"});
  // The lens camera measured by the study is the lens-mtf stage's own measurement, bit for bit.
  const auto own = read_json(root / "lens" / "lens_mtf.json");
  const auto& measured = table.at("designs")[2].at("points");
  REQUIRE(measured.size() == own.at("points").size());
  for (std::size_t k = 0; k < measured.size(); ++k)
    CHECK(measured[k].at("mtf50_cycles_per_cell").get<double>() ==
          own.at("points")[k].at("mtf50_cycles_per_cell").get<double>());
  // The claims once per decoder, the lens claim among them.
  int lens_claims = 0;
  for (const auto& claim : table.at("claims")) {
    const auto text = claim.at("claim").get<std::string>();
    CHECK((text.rfind("U*: ", 0) == 0 || text.rfind("F*: ", 0) == 0));
    lens_claims += text.find("Fresnel-lens camera beyond 12 deg") != std::string::npos;
  }
  CHECK(lens_claims == 2);
}
