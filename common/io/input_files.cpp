#include "common/io/input_files.h"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <map>
#include <mutex>

#include "common/core/errors.h"
#include "common/core/sha256.h"
#include "common/io/hdf5_file.h"

namespace lwir::io {
namespace {

struct FileState {
  std::int64_t size = -1, mtime_ns = 0;  // size -1: missing
};

FileState file_state(const std::filesystem::path& path) {
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0) return {};
  return {std::int64_t(status.st_size),
          std::int64_t(status.st_mtim.tv_sec) * 1000000000 + status.st_mtim.tv_nsec};
}

struct Listing {
  std::size_t count = 0;
  std::string sha256;
};

Listing list_tree(const std::filesystem::path& directory) {
  std::vector<std::string> names;
  std::error_code error;
  for (auto it = std::filesystem::recursive_directory_iterator(
           directory, std::filesystem::directory_options::skip_permission_denied, error);
       !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error))
    if (it->is_regular_file(error))
      names.push_back(it->path().lexically_relative(directory).generic_string());
  std::sort(names.begin(), names.end());
  Sha256 hash;
  for (const auto& name : names) {
    hash.update(name);
    hash.update("\n", 1);
  }
  return {names.size(), hash.hex_digest()};
}

struct Noted {
  std::mutex mutex;
  std::map<std::string, nlohmann::json> files, trees;
};

Noted& noted() {
  static Noted instance;
  return instance;
}

}  // namespace

void note_input_file(const std::filesystem::path& path) {
  const std::string key = path.lexically_normal().string();
  {
    std::lock_guard lock(noted().mutex);
    if (noted().files.count(key)) return;
  }
  const auto state = file_state(path);
  if (state.size < 0) throw RuntimeError(fmt::format("{}: cannot read this input", key));
  const std::string sha = sha256_file_hex(path.string());
  std::lock_guard lock(noted().mutex);
  noted().files[key] = nlohmann::json::array({key, state.size, state.mtime_ns, sha});
}

void note_input_tree(const std::filesystem::path& directory) {
  const std::string key = directory.lexically_normal().string();
  {
    std::lock_guard lock(noted().mutex);
    if (noted().trees.count(key)) return;
  }
  const auto listing = list_tree(directory);
  std::lock_guard lock(noted().mutex);
  noted().trees[key] = nlohmann::json::array({key, listing.count, listing.sha256});
}

void note_input_path(const std::filesystem::path& path) {
  if (!std::filesystem::is_directory(path)) {
    note_input_file(path);
    return;
  }
  note_input_tree(path);
  std::error_code error;
  for (auto it = std::filesystem::recursive_directory_iterator(path, error);
       !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error))
    if (it->is_regular_file(error)) note_input_file(it->path());
}

nlohmann::json noted_input_files() {
  std::lock_guard lock(noted().mutex);
  if (noted().files.empty() && noted().trees.empty()) return nullptr;
  nlohmann::json manifest = {{"files", nlohmann::json::array()},
                             {"trees", nlohmann::json::array()}};
  for (const auto& [key, entry] : noted().files) manifest["files"].push_back(entry);
  for (const auto& [key, entry] : noted().trees) manifest["trees"].push_back(entry);
  return manifest;
}

std::vector<std::string> input_file_changes(const nlohmann::json& manifest) {
  std::vector<std::string> changes;
  if (!manifest.is_object()) return changes;
  static const nlohmann::json kNone = nlohmann::json::array();
  const auto& files = manifest.contains("files") ? manifest.at("files") : kNone;
  const auto& trees = manifest.contains("trees") ? manifest.at("trees") : kNone;
  for (const auto& entry : files) {  // by reference: a KAIST manifest has 190,000 entries
    const auto& path = entry.at(0).get_ref<const std::string&>();
    const auto state = file_state(path);
    if (state.size < 0) {
      changes.push_back("removed: " + path);
    } else if (state.size != entry.at(1).get<std::int64_t>()) {
      changes.push_back("changed: " + path);
    } else if (state.mtime_ns != entry.at(2).get<std::int64_t>() &&
               sha256_file_hex(path) != entry.at(3).get_ref<const std::string&>()) {
      changes.push_back("changed: " + path);  // same size, new time: the content decides
    }
  }
  for (const auto& entry : trees) {
    const std::string path = entry.at(0).get<std::string>();
    const auto listing = list_tree(path);
    if (listing.sha256 != entry.at(2).get<std::string>())
      changes.push_back(fmt::format("files added or removed under {} ({} files, were {})", path,
                                    listing.count, entry.at(1).get<std::size_t>()));
  }
  return changes;
}

std::vector<std::string> artifact_input_changes(const std::filesystem::path& artifact) {
  if (!std::filesystem::exists(artifact)) return {};
  nlohmann::json manifest;
  try {
    const auto file = Hdf5File::open_read_only(artifact.string());
    if (!file.exists("/input_files")) return {};
    const auto bytes = file.read<std::uint8_t>("/input_files").data;
    manifest = nlohmann::json::parse(std::string(bytes.begin(), bytes.end()));
  } catch (const std::exception&) {
    return {};
  }
  return input_file_changes(manifest);
}

}  // namespace lwir::io
