// Columns of F on demand (--directions, through the column cache) and the mask's transmission
// in F: a phase-etched mask, a material table that misses a wavelength.
#include <catch2/catch.hpp>

#include "kirchhoff_test_run.h"

using namespace lwir;
using namespace lwir::test::kirchhoff;
using Catch::Matchers::Contains;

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
