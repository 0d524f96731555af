#include "common/config/run_config.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "common/core/errors.h"
#include "common/core/sha256.h"

namespace lwir::config {

RunConfig::RunConfig(std::string file_path, nlohmann::json document, nlohmann::json effective)
    : file_path_(std::move(file_path)),
      document_(std::move(document)),
      effective_(std::move(effective)) {}

std::string RunConfig::name() const {
  return std::filesystem::path(file_path_).stem().string();
}

bool RunConfig::has_section(const std::string& section) const {
  return document_.contains(section);
}

ConfigNode RunConfig::section(const std::string& section, const std::string& needed_by) {
  if (!has_section(section))
    throw ConfigError(fmt::format("{}: {}: required section is missing (read by {})", file_path_,
                                  section, needed_by));
  return ConfigNode(document_.at(section), section, file_path_, scratch_[section]);
}

std::string RunConfig::canonical_slice(const std::vector<std::string>& sections) const {
  // nlohmann::json objects are std::map-backed, so dump() emits sorted keys: a canonical form.
  nlohmann::json slice = nlohmann::json::object();
  for (const auto& section : sections) {
    if (!effective_.contains(section))
      throw ConfigError(fmt::format("{}: {}: required section is missing", file_path_, section));
    slice[section] = effective_.at(section);
  }
  return slice.dump();
}

nlohmann::json RunConfig::effective_value(const std::string& key_path) const {
  const nlohmann::json* node = &effective_;
  std::size_t start = 0;
  while (start <= key_path.size()) {
    const auto end = std::min(key_path.find('.', start), key_path.size());
    const std::string key = key_path.substr(start, end - start);
    if (key.empty())
      throw ConfigError(fmt::format("{}: key path '{}' has an empty key", file_path_, key_path));
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &node->at(key);
    start = end + 1;
  }
  return *node;
}

std::string RunConfig::slice_sha256(const std::vector<std::string>& sections) const {
  return sha256_hex(canonical_slice(sections));
}

namespace {

constexpr const char* kExtendsKey = "extends";
constexpr int kMaxExtendsDepth = 8;

// Where the parser is, as a key path ("ura.q", "misalignment.offsets_um[2]"), for messages;
// and the keys seen so far in each open object, to refuse a key given twice.
constexpr std::size_t kMaxNesting = 64;
struct TooDeep {
  std::string where;
};

class ParsePosition {
 public:
  bool on_event(int depth, nlohmann::json::parse_event_t event, const nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    const auto level = std::size_t(depth);
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        // No config nests deeper than a few levels; a bound keeps a hostile file from costing
        // memory and stack (a clear error, never a crash).
        if (level >= kMaxNesting) throw TooDeep{path()};
        frames_.resize(level + 1);
        frames_[level] = Frame{event == Event::array_start, {}, "", 0};
        break;
      case Event::key: {
        auto& frame = frames_.at(level - 1);
        const std::string key = parsed.get<std::string>();
        if (!frame.keys.insert(key).second) duplicate_ = path_with(key);
        frame.current = key;
        break;
      }
      case Event::value:
        if (level >= 1 && frames_.at(level - 1).is_array) ++frames_.at(level - 1).index;
        break;
      case Event::object_end:
      case Event::array_end:
        frames_.resize(level);
        if (level >= 1 && frames_.at(level - 1).is_array) ++frames_.at(level - 1).index;
        break;
    }
    return true;
  }
  const std::string& duplicate() const { return duplicate_; }
  std::string path() const { return path_with(""); }

 private:
  struct Frame {
    bool is_array = false;
    std::set<std::string> keys;
    std::string current;
    std::size_t index = 0;
  };
  std::string path_with(const std::string& last_key) const {
    std::string path;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const auto& frame = frames_[i];
      if (frame.is_array) {
        path += fmt::format("[{}]", frame.index);
      } else {
        const std::string& key =
            i + 1 == frames_.size() && !last_key.empty() ? last_key : frame.current;
        if (key.empty()) continue;
        path += (path.empty() ? "" : ".") + key;
      }
    }
    return path;
  }
  std::vector<Frame> frames_;
  std::string duplicate_;
};

nlohmann::json read_json_object(const std::string& file_path) {
  std::error_code ignored;
  if (std::filesystem::is_directory(file_path, ignored))
    throw ConfigError(fmt::format("{}: is a directory, not a config file", file_path));
  std::ifstream in(file_path);
  if (!in) throw ConfigError(fmt::format("{}: cannot open config file", file_path));
  nlohmann::json document;
  ParsePosition position;
  try {
    document = nlohmann::json::parse(
        in,
        [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
          return position.on_event(depth, event, parsed);
        },
        /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const TooDeep& deep) {
    throw ConfigError(fmt::format("{}: {}nested deeper than {} levels", file_path,
                                  deep.where.empty() ? "" : deep.where + ": ", kMaxNesting));
  } catch (const nlohmann::json::parse_error& error) {  // syntax: the message has line and column
    throw ConfigError(fmt::format("{}: not valid JSON: {}", file_path, error.what()));
  } catch (const nlohmann::json::exception& error) {
    // A number beyond the double range (out_of_range 406): the key it was given for.
    const std::string where = position.path();
    throw ConfigError(fmt::format("{}: {}not valid JSON: {}", file_path,
                                  where.empty() ? "" : where + ": ", error.what()));
  }
  if (!position.duplicate().empty())
    throw ConfigError(
        fmt::format("{}: {}: the key is given twice in one object (JSON would keep only the last)",
                    file_path, position.duplicate()));
  if (!document.is_object())
    throw ConfigError(fmt::format("{}: the top level must be a JSON object", file_path));
  return document;
}

std::string base_config_path(const std::string& file_path, const nlohmann::json& document) {
  if (!document.contains(kExtendsKey)) return {};
  const auto& base_name = document.at(kExtendsKey);
  if (!base_name.is_string() || base_name.get<std::string>().empty())
    throw ConfigError(
        fmt::format("{}: {}: must be the path of a base config", file_path, kExtendsKey));
  return (std::filesystem::path(file_path).parent_path() / base_name.get<std::string>()).string();
}

// A document with its "extends" chain resolved: the base file (relative to the extending file)
// patched by the extending document as an RFC 7386 merge patch (objects merge key by key, other
// values replace, null removes a key). Lets study variants state only what differs.
nlohmann::json resolve_extends(const std::string& file_path, int depth) {
  nlohmann::json document = read_json_object(file_path);
  if (!document.contains(kExtendsKey)) return document;
  const auto base_path = base_config_path(file_path, document);
  if (depth >= kMaxExtendsDepth)
    throw ConfigError(fmt::format("{}: {}: more than {} levels (a cycle?)", file_path, kExtendsKey,
                                  kMaxExtendsDepth));
  nlohmann::json merged = resolve_extends(base_path, depth + 1);
  document.erase(kExtendsKey);
  merged.merge_patch(document);
  return merged;
}

}  // namespace

nlohmann::json resolve_config_document(const std::string& file_path) {
  return resolve_extends(file_path, 0);
}

std::string base_config_path(const std::string& file_path) {
  return base_config_path(file_path, read_json_object(file_path));
}

RunConfig load_run_config(const std::string& file_path, const SectionRegistry& registry,
                          const std::vector<CrossCheck>& cross_checks,
                          const std::vector<ValueOverride>& overrides) {
  nlohmann::json document = resolve_extends(file_path, 0);
  for (const auto& entry : overrides)
    if (document.contains(entry.section) && document[entry.section].is_object())
      document[entry.section][entry.key] = entry.value;

  nlohmann::json effective = nlohmann::json::object();
  for (const auto& item : document.items()) {
    const std::string& key = item.key();
    if (key == kDescriptionKey) {
      if (!item.value().is_string())
        throw ConfigError(fmt::format("{}: {}: must be a string", file_path, key));
      continue;
    }
    const auto validator = registry.find(key);
    if (validator == registry.end()) {
      std::vector<std::string> known;
      for (const auto& entry : registry) known.push_back(entry.first);
      throw ConfigError(fmt::format("{}: {}: unknown section (known: {}, {})", file_path, key,
                                    kDescriptionKey, fmt::join(known, ", ")));
    }
    ConfigNode node(item.value(), key, file_path, effective[key]);
    validator->second(node);
  }
  RunConfig config(file_path, std::move(document), std::move(effective));
  for (const auto& check : cross_checks) check(config);
  return config;
}

}  // namespace lwir::config
