#pragma once
// A whole run config (configs/<name>.json): parsed, validated section by section against the
// registry of known sections, and sliced into the canonical per-stage JSON that keys the DAG.
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/config/config_node.h"

namespace lwir::config {

// Validates one top-level section; reads every key it accepts and calls finish().
using SectionValidator = std::function<void(ConfigNode&)>;
using SectionRegistry = std::map<std::string, SectionValidator>;
class RunConfig;
// A rule across sections (e.g. the mask kind must suit the pattern family); throws ConfigError.
using CrossCheck = std::function<void(RunConfig&)>;

// Top-level keys that are documentation, not configuration: never part of a slice.
inline constexpr const char* kDescriptionKey = "description";

class RunConfig {
 public:
  RunConfig(std::string file_path, nlohmann::json document, nlohmann::json effective);

  const std::string& file_path() const { return file_path_; }
  // The document with its `extends` chain resolved, as given (no defaults).
  const nlohmann::json& document() const { return document_; }
  // File name without directory and extension: the run's name, as in artifacts/<name>/.
  std::string name() const;
  bool has_section(const std::string& section) const;
  // A fresh node over a section for a stage to parse; throws ConfigError if the section is absent.
  ConfigNode section(const std::string& section, const std::string& needed_by);

  // Canonical JSON (sorted keys, effective values with defaults) of the given sections.
  std::string canonical_slice(const std::vector<std::string>& sections) const;
  // The effective value (defaults applied) at `key_path`, "section.key[.key...]"; null when the
  // section or a key on the path is absent.
  nlohmann::json effective_value(const std::string& key_path) const;
  std::string slice_sha256(const std::vector<std::string>& sections) const;

 private:
  std::string file_path_;
  nlohmann::json document_;
  nlohmann::json effective_;
  std::map<std::string, nlohmann::json> scratch_;  // effective values written by stage parses
};

// A string value set from outside the file (`source` names it in messages), applied after
// `extends` and before validation; ignored when the document has no such section.
struct ValueOverride {
  std::string section, key, value, source;
};

// Reads and validates the file. Throws ConfigError naming the file, key path and rule: also for
// a key given twice in one object (JSON would keep the last silently) and for a number out of
// the double range (1e999).
// A config file with its `extends` chain resolved (the document load_run_config validates).
nlohmann::json resolve_config_document(const std::string& file_path);
// The path of the config that `file_path` extends (its `extends` value, relative to the file's
// folder, joined to it); empty when the file extends none.
std::string base_config_path(const std::string& file_path);

RunConfig load_run_config(const std::string& file_path, const SectionRegistry& registry,
                          const std::vector<CrossCheck>& cross_checks = {},
                          const std::vector<ValueOverride>& overrides = {});

}  // namespace lwir::config
