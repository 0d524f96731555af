#include "common/kaist/kaist_layout.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

#include "common/core/errors.h"

namespace lwir::kaist {

namespace fs = std::filesystem;

std::string FrameId::key() const {
  return fmt::format("set{:02d}/V{:03d}/I{:05d}", set, video, frame);
}
std::string FrameId::flat_key() const {
  return fmt::format("set{:02d}_V{:03d}_I{:05d}", set, video, frame);
}

std::optional<FrameId> parse_frame_key(const std::string& text) {
  static const std::regex pattern(R"(set(\d+)[/_]V(\d+)[/_](?:(?:visible|lwir)/)?I(\d+))");
  std::smatch match;
  if (!std::regex_search(text, match, pattern)) return std::nullopt;
  return FrameId{std::stoi(match[1]), std::stoi(match[2]), std::stoi(match[3])};
}

std::vector<FrameFiles> find_frames(const std::string& root) {
  const fs::path images = fs::path(root) / "images";
  if (!fs::is_directory(images))
    throw RuntimeError(fmt::format("{}: not a KAIST root (no images/ directory)", root));
  std::map<FrameId, FrameFiles> frames;
  for (const auto& entry : fs::recursive_directory_iterator(images)) {
    if (!entry.is_regular_file()) continue;
    const auto& path = entry.path();
    const std::string extension = path.extension().string();
    if (extension != ".jpg" && extension != ".png" && extension != ".jpeg") continue;
    const std::string modality = path.parent_path().filename().string();
    if (modality != "visible" && modality != "lwir") continue;
    const auto id = parse_frame_key(fs::relative(path, images).generic_string());
    if (!id) continue;
    auto& files = frames[*id];
    files.id = *id;
    (modality == "lwir" ? files.lwir : files.visible) = path.string();
  }
  std::vector<FrameFiles> result;
  for (auto& [id, files] : frames) {
    const fs::path annotation = fs::path(root) / "annotations" / fmt::format("set{:02d}", id.set) /
                                fmt::format("V{:03d}", id.video) /
                                fmt::format("I{:05d}.txt", id.frame);
    if (fs::is_regular_file(annotation)) files.annotation = annotation.string();
    result.push_back(files);
  }
  return result;
}

bool keep_by_stride(const FrameId& id, int train_stride, int test_stride) {
  const int stride = id.train() ? train_stride : test_stride;
  return stride <= 1 || (id.frame + 1) % stride == 0;
}

std::vector<FrameId> read_frame_list(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RuntimeError(fmt::format("{}: cannot read the frame list", path));
  std::vector<FrameId> ids;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto id = parse_frame_key(line);
    if (!id)
      throw RuntimeError(
          fmt::format("{}:{}: not a frame key (setXX/VYYY/IZZZZZ): '{}'", path, number, line));
    ids.push_back(*id);
  }
  return ids;
}

}  // namespace lwir::kaist
