#include "common/report/html_report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

#include "common/core/errors.h"
#include "common/io/atomic_file.h"

namespace lwir::report {

std::string escape_html(const std::string& text) {
  std::string escaped;
  escaped.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

HtmlReport::HtmlReport(std::filesystem::path directory) : directory_(std::move(directory)) {
  std::filesystem::create_directories(directory_);
}

void HtmlReport::heading(const std::string& text, int level) {
  body_ += fmt::format("<h{0}>{1}</h{0}>\n", level, escape_html(text));
}

void HtmlReport::paragraph(const std::string& text) {
  body_ += "<p>" + escape_html(text) + "</p>\n";
}

void HtmlReport::table(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
  body_ += "<table>\n<tr>";
  for (const auto& cell : header) body_ += "<th>" + escape_html(cell) + "</th>";
  body_ += "</tr>\n";
  for (const auto& row : rows) {
    body_ += "<tr>";
    for (const auto& cell : row) body_ += "<td>" + escape_html(cell) + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
}

void HtmlReport::missing(const std::string& what, const std::string& how_to_make) {
  body_ += fmt::format("<p class=\"missing\">Not available: {}. {}</p>\n", escape_html(what),
                       escape_html(how_to_make));
}

bool HtmlReport::figure(const std::filesystem::path& image, const std::string& caption,
                        const std::string& how_to_make, const std::string& prefix) {
  if (!std::filesystem::is_regular_file(image)) {
    missing(image.string(), how_to_make);
    return false;
  }
  const std::string name = prefix + image.filename().string();
  io::AtomicFile copy(directory_ / name, io::Durability::rename_only);
  std::filesystem::copy_file(image, copy.temporary_path(),
                             std::filesystem::copy_options::overwrite_existing);
  copy.commit();
  image_files_.push_back(name);
  body_ += fmt::format(
      "<figure><a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\"></a>"
      "<figcaption>{1}</figcaption></figure>\n",
      escape_html(name), escape_html(caption));
  return true;
}

std::filesystem::path HtmlReport::write(const std::string& title, const std::string& footer) const {
  const std::string html = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{0}</title>\n"
      "<style>\n"
      "body {{ font-family: sans-serif; max-width: 1100px; margin: 2em auto; color: #222; }}\n"
      "table {{ border-collapse: collapse; margin: 0.5em 0 1em; }}\n"
      "th, td {{ border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: left; }}\n"
      "th {{ background: #eee; }}\n"
      "figure {{ display: inline-block; margin: 0.5em 1em 1em 0; vertical-align: top; }}\n"
      "img {{ max-width: 100%; max-height: 520px; image-rendering: pixelated; "
      "border: 1px solid #ccc; }}\n"

      "figcaption {{ font-size: 0.9em; color: #555; max-width: 520px; }}\n"
      ".missing {{ color: #a40; }}\n"
      "footer {{ margin-top: 3em; font-size: 0.8em; color: #777; }}\n"
      "</style>\n</head>\n<body>\n<h1>{0}</h1>\n{1}<footer>{2}</footer>\n</body>\n</html>\n",
      escape_html(title), body_, escape_html(footer));
  // Written under a temporary name in the same directory (same relative links), checked, and
  // only then renamed: a report whose images cannot load never appears as index.html.
  const auto path = directory_ / "index.html";
  io::AtomicFile atomic(path);
  {
    std::ofstream out(atomic.temporary_path());
    out << html;
    if (!out.flush()) throw RuntimeError(fmt::format("{}: cannot write", path.string()));
  }
  const auto problems = unloadable_images(atomic.temporary_path());
  if (!problems.empty())
    throw RuntimeError(
        fmt::format("{}: images that cannot load: {}", path.string(), fmt::join(problems, "; ")));
  atomic.commit();
  return path;
}

namespace {
// The inverse of escape_html, for the attribute values the checker reads back.
std::string unescape_html(std::string text) {
  const std::pair<const char*, const char*> entities[] = {
      {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}};
  for (const auto& [entity, character] : entities)
    for (std::size_t at = text.find(entity); at != std::string::npos;
         at = text.find(entity, at + 1))
      text.replace(at, std::strlen(entity), character);
  return text;
}
}  // namespace

std::vector<std::string> unloadable_images(const std::filesystem::path& html_file) {
  std::ifstream in(html_file);
  if (!in) throw RuntimeError(fmt::format("{}: cannot open", html_file.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string html = buffer.str();
  std::vector<std::string> problems;
  const std::regex image_tag(R"re(<img[^>]*\ssrc="([^"]*)")re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), image_tag);
       it != std::sregex_iterator(); ++it) {
    const std::string source = unescape_html((*it)[1].str());
    if (source.empty() || source.front() == '/' || source.find("://") != std::string::npos ||
        source.find("..") != std::string::npos) {
      problems.push_back(source + ": not a file inside the report");
      continue;
    }
    std::ifstream image(html_file.parent_path() / source, std::ios::binary);
    if (!image) {
      problems.push_back(source + ": missing");
      continue;
    }
    unsigned char magic[8] = {};
    image.read(reinterpret_cast<char*>(magic), 8);
    const bool png = image.gcount() == 8 && magic[0] == 0x89 && magic[1] == 'P' &&
                     magic[2] == 'N' && magic[3] == 'G';
    const bool jpeg = image.gcount() >= 3 && magic[0] == 0xFF && magic[1] == 0xD8;
    if (!png && !jpeg) problems.push_back(source + ": neither PNG nor JPEG");
  }
  return problems;
}

}  // namespace lwir::report
