#pragma once
// A self-contained HTML report: one directory holding index.html and copies of every image it
// shows (relative links, no scripts, no external resources), so the folder can be moved, zipped
// or opened from any browser. Each file is written atomically; index.html is written last, so
// its presence means the report is complete.
#include <filesystem>
#include <string>
#include <vector>

namespace lwir::report {

std::string escape_html(const std::string& text);

class HtmlReport {
 public:
  explicit HtmlReport(std::filesystem::path directory);

  void heading(const std::string& text, int level = 2);
  void paragraph(const std::string& text);
  // A table; cells are escaped text.
  void table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows);
  // Copies `image` into the report (prefixing its name with `prefix` if given) and shows it with
  // `caption`. A missing file becomes a visible note naming it and `how_to_make` it; returns
  // whether the image was there.
  bool figure(const std::filesystem::path& image, const std::string& caption,
              const std::string& how_to_make, const std::string& prefix = "");
  // A visible "not available" note.
  void missing(const std::string& what, const std::string& how_to_make);

  // Writes index.html with `title` once every image it shows loads (else RuntimeError, and no
  // index.html); returns its path.
  std::filesystem::path write(const std::string& title, const std::string& footer) const;
  const std::vector<std::string>& image_files() const { return image_files_; }

 private:
  std::filesystem::path directory_;
  std::string body_;
  std::vector<std::string> image_files_;
};

// The images an HTML file refers to (<img src>) that are missing or not a PNG/JPEG file, as
// "src: why" lines; empty when every image can be loaded. Also refuses absolute or remote
// sources (the report must stay self-contained).
std::vector<std::string> unloadable_images(const std::filesystem::path& html_file);

}  // namespace lwir::report
