// The HTML report builder: escaping, copied figures, notes for missing ones, and the image check
// that the report stage (and the browser test in tests/pipeline) rely on.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "common/io/image_io.h"
#include "common/report/html_report.h"
#include "test_helpers.h"

using Catch::Matchers::Contains;
using lwir::report::HtmlReport;
using lwir::report::unloadable_images;

namespace {
std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}
}  // namespace

TEST_CASE("HTML report: figures are copied, missing ones noted, text escaped", "[report]") {
  lwir::test::ScratchDirectory scratch("report");
  const auto image = scratch / "plot.png";
  lwir::io::Image pixels{4, 3, 1, std::vector<float>(12, 0.5f)};
  lwir::io::write_image(image.string(), pixels, lwir::io::SampleFormat::uint8);

  HtmlReport report(scratch / "out");
  report.heading("Camera <1>");
  report.paragraph("mu = 1e-3 & \"quoted\"");
  report.table({"a", "b"}, {{"1", "<2>"}});
  CHECK(report.figure(image, "a plot", "make it"));
  CHECK(report.figure(image, "the same, renamed", "", "copy_"));
  CHECK_FALSE(report.figure(scratch / "absent.png", "absent", "Run make absent."));
  const auto index = report.write("Title & co", "footer");
  const auto html = read_text(index);
  CHECK(html.find("<title>Title &amp; co</title>") != std::string::npos);
  CHECK(html.find("<h2>Camera &lt;1&gt;</h2>") != std::string::npos);
  CHECK(html.find("<a href=\"plot.png\"><img src=\"plot.png\" alt=\"a plot\"></a>") !=
        std::string::npos);
  CHECK(html.find("mu = 1e-3 &amp; &quot;quoted&quot;") != std::string::npos);
  CHECK(html.find("<td>&lt;2&gt;</td>") != std::string::npos);
  CHECK(html.find("Not available: ") != std::string::npos);
  CHECK(html.find("Run make absent.") != std::string::npos);
  CHECK(report.image_files() == std::vector<std::string>{"plot.png", "copy_plot.png"});
  CHECK(std::filesystem::file_size(scratch / "out" / "copy_plot.png") ==
        std::filesystem::file_size(image));
  CHECK(unloadable_images(index).empty());

  // Each way an image can fail to load is named.
  lwir::test::write_text(scratch / "out" / "text.png", "not an image");
  lwir::test::write_text(scratch / "out" / "bad.html",
                         "<img src=\"plot.png\"><img alt=\"x\" src=\"gone.png\">"
                         "<img src=\"text.png\"><img src=\"/etc/x.png\">"
                         "<img src=\"https://example.org/x.png\"><img src=\"../plot.png\">");
  // A report whose image is missing is refused and leaves no index.html.
  HtmlReport broken(scratch / "broken");
  broken.figure(image, "a plot", "");
  std::filesystem::remove(scratch / "broken" / "plot.png");
  CHECK_THROWS_WITH(broken.write("t", ""), Contains("images that cannot load: plot.png: missing"));
  CHECK_FALSE(std::filesystem::exists(scratch / "broken" / "index.html"));

  const auto problems = unloadable_images(scratch / "out" / "bad.html");
  REQUIRE(problems.size() == 5);
  CHECK(problems[0] == "gone.png: missing");
  CHECK(problems[1] == "text.png: neither PNG nor JPEG");
  CHECK(problems[2] == "/etc/x.png: not a file inside the report");
  CHECK(problems[3] == "https://example.org/x.png: not a file inside the report");
  CHECK(problems[4] == "../plot.png: not a file inside the report");
}
