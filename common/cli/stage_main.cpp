#include "common/cli/stage_main.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <malloc.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>

#include "common/cli/shard.h"
#include "common/config/run_config.h"
#include "common/core/code_version.h"
#include "common/core/errors.h"
#include "common/core/hold_point.h"
#include "common/fft/fft.h"
#include "common/io/artifact.h"
#include "common/io/hdf5_file.h"
#include "common/io/input_files.h"
#include "common/io/library_versions.h"
#include "common/io/run_directory.h"
#include "common/logging/log.h"
#include "common/pipeline/resource_estimate.h"

namespace lwir::cli {
namespace {

struct Options {
  std::string config_path = "configs/demo.json";
  std::string artifact_dir;  // default artifacts/<run name>
  int threads = 0;
  bool print_slice = false;
  bool print_slices = false;
  bool print_dag = false;
  std::string print_value;  // a key path of the config, for make (no JSON read by sed)
  bool print_base = false;
  bool print_resources = false;
  bool describe = false;
  bool no_wait = false;  // refuse instead of waiting when another stage holds the run's lock
  bool force = false;    // run even when the resource estimate exceeds this machine
  std::map<std::string, std::string> stage_options;
};

std::string stage_option_help(const pipeline::StageInfo& stage) {
  std::string help;
  for (const auto& [name, text] : stage.options) help += fmt::format("  --{:<14} {}\n", name, text);
  return help;
}

void print_help(const pipeline::StageInfo& stage) {
  std::cout << fmt::format(
      "lwir-{0}: {1}\n\n"
      "usage: lwir-{0} [--config FILE] [--artifacts DIR] [--threads N] [--no-wait] [--force]\n"
      "       lwir-{0} --print-slice | --print-slices | --print-resources [--config FILE]\n"
      "                [--threads N]\n"
      "       lwir-{0} --print-value KEY | --print-base [--config FILE]\n"
      "       lwir-{0} --describe | --print-dag | --version | --help\n\n"
      "  --config FILE    run config (default configs/demo.json)\n"
      "  --artifacts DIR  where artifacts of this run live (default artifacts/<config name>)\n"
      "  --threads N      worker threads (default: all cores)\n"
      "  --no-wait        exit 1 instead of waiting when another stage or make holds the run\n"
      "                   directory's lock (<artifacts>/.lock)\n"
      "  --force          run although the estimated peak memory or disk of this stage or of\n"
      "                   one downstream exceeds what this machine has\n"
      "  --print-slice    print the canonical JSON of the config sections this stage reads\n"
      "                   ({2}) after validating the whole config, and exit\n"
      "  --print-slices   the same for every stage of the main pipeline, a line each:\n"
      "                   NAME, a tab, the slice (or '!' and the error); with --artifacts,\n"
      "                   also lines of NAME, a tab, '^' and the first key changed since its\n"
      "                   artifact was made (or its stamp), or '~' and the first input file\n"
      "                   read by path that changed\n"
      "                   since the stage ran; for make and `make status`\n"
      "  --print-resources  print this stage's estimated peak memory, disk and (where modelled)\n"
      "                   wall time on --threads threads (of one --shard I/N) as JSON, and exit\n"
      "  --print-value KEY  print the config's effective value at KEY (section.key...), after\n"
      "                   validating the whole config: a string as it is, a list an element a\n"
      "                   line, nothing when absent or null, else JSON (for make and scripts)\n"
      "  --print-base     print the path of the config this one extends, if any\n"
      "  --describe       print the stage's sections, inputs and outputs as JSON\n"
      "  --print-dag      print the main pipeline's make rules (Makefile.pipeline includes "
      "them)\n{5}\n"
      "Reads: {3}. Writes: {4}.\n"
      "Exit codes: 0 done, 1 runtime failure, 2 usage or config error.\n",
      stage.name, stage.summary, fmt::join(stage.sections, ", "),
      stage.inputs.empty() ? "the config only" : fmt::format("{}", fmt::join(stage.inputs, ", ")),
      stage.artifact, stage_option_help(stage));
}

std::string require_value(int argc, char** argv, int& i) {
  if (i + 1 >= argc) throw ConfigError(fmt::format("option {} needs a value", argv[i]));
  // `--artifacts --threads 1` is a missing value, not a directory called "--threads".
  if (std::string_view(argv[i + 1]).starts_with("--"))
    throw ConfigError(
        fmt::format("option {} needs a value, got the option {}", argv[i], argv[i + 1]));
  // `--artifacts ""` (an unset shell variable) must not fall back to a default directory.
  if (argv[i + 1][0] == '\0')
    throw ConfigError(fmt::format("option {}: the value is empty", argv[i]));
  return argv[++i];
}

// Returns false when the invocation was fully handled (help, version, describe).
bool parse_options(int argc, char** argv, const pipeline::StageInfo& stage, Options& options) {
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    if (argument == "--help" || argument == "-h") {
      print_help(stage);
      return false;
    } else if (argument == "--version") {
      std::cout << fmt::format("lwir-{} stage version {}, code {}\n{}\n", stage.name, stage.version,
                               code_version(), library_versions().dump(2));
      return false;
    } else if (argument == "--describe") {
      options.describe = true;
    } else if (argument == "--config") {
      options.config_path = require_value(argc, argv, i);
    } else if (argument == "--artifacts") {
      options.artifact_dir = require_value(argc, argv, i);
    } else if (argument == "--threads") {
      const std::string value = require_value(argc, argv, i);
      try {
        std::size_t used = 0;
        options.threads = std::stoi(value, &used);
        if (used != value.size() || options.threads < 0) throw ConfigError(value);
      } catch (const std::exception&) {
        throw ConfigError(fmt::format("--threads: '{}' is not a non-negative integer", value));
      }
    } else if (argument == "--print-slice") {
      options.print_slice = true;
    } else if (argument == "--print-slices") {
      options.print_slices = true;
    } else if (argument == "--print-resources") {
      options.print_resources = true;
    } else if (argument == "--print-value") {
      options.print_value = require_value(argc, argv, i);
    } else if (argument == "--print-base") {
      options.print_base = true;
    } else if (argument == "--print-dag") {
      options.print_dag = true;
    } else if (argument == "--no-wait") {
      options.no_wait = true;
    } else if (argument == "--force") {
      options.force = true;
    } else if (argument.rfind("--", 0) == 0 &&
               std::any_of(stage.options.begin(), stage.options.end(),
                           [&](const auto& option) { return "--" + option.first == argument; })) {
      const std::string name = argument.substr(2);
      if (options.stage_options.count(name))
        throw ConfigError(fmt::format("option {} given twice (give it once)", argument));
      options.stage_options[name] = require_value(argc, argv, i);
    } else {
      throw ConfigError(fmt::format("unknown option '{}' (see --help)", argument));
    }
  }
  return true;
}

// For --print-value: a string as it is, a list an element a line, nothing for null, else JSON.
// A string holding a control character (a newline would split one path into two lines for the
// reader) is refused, naming `where`.
void print_value_lines(const nlohmann::json& value, const std::string& where) {
  const auto line = [&](const nlohmann::json& element) {
    if (!element.is_string()) return element.dump();
    const auto& text = element.get_ref<const std::string&>();
    if (std::any_of(text.begin(), text.end(),
                    [](char c) { return (unsigned char)c < 0x20 || c == 0x7f; }))
      throw ConfigError(
          fmt::format("{}: {} holds a control character (a newline or tab): not a "
                      "usable path or value",
                      where, element.dump()));
    return text;
  };
  if (value.is_null()) return;
  std::string printed;
  if (value.is_array())
    for (const auto& element : value) printed += line(element) + "\n";
  else
    printed = line(value) + "\n";
  std::cout << printed;
}

}  // namespace

void keep_freed_memory_for_reuse() {
  // Frame-sized buffers (a 640 x 512 RGB float image is 3.9 MB) are above glibc's default mmap
  // threshold, so every batch would map fresh pages and fault them in again; page faults cost
  // as much as the JPEG decoding on this class of VM. Heap them, and keep freed heap for reuse.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

namespace {

// The keys of a stage's slice whose values differ from the slice its artifact was made from
// ("reconstruct.batch 64 → 65", "ura.shape added", "... removed"), for `make status`; none when
// there is neither an artifact that records its slice nor a stamp. The artifact's own record
// comes first: a make that was stopped before the stage ran has already rewritten the stamp.
std::vector<std::string> slice_changes(const std::filesystem::path& artifact,
                                       const std::filesystem::path& stamp,
                                       const std::string& slice) {
  std::string recorded;
  if (const auto made_from = io::recorded_config_slice(artifact)) {
    recorded = *made_from;
  } else {
    std::ifstream in(stamp);
    if (!in) return {};
    recorded.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  nlohmann::json before;
  try {
    before = nlohmann::json::parse(recorded).flatten();
  } catch (const nlohmann::json::exception&) {
    return {"the recorded slice is unreadable"};
  }
  const auto now = nlohmann::json::parse(slice).flatten();
  const auto key_of = [](const std::string& pointer) {
    std::string key = pointer.substr(1);
    std::replace(key.begin(), key.end(), '/', '.');
    return key;
  };
  std::vector<std::string> changes;
  for (const auto& [pointer, value] : now.items()) {
    if (!before.contains(pointer))
      changes.push_back(fmt::format("{} {} (added)", key_of(pointer), value.dump()));
    else if (before[pointer] != value)
      changes.push_back(
          fmt::format("{} {} → {}", key_of(pointer), before[pointer].dump(), value.dump()));
  }
  for (const auto& [pointer, value] : before.items())
    if (!now.contains(pointer))
      changes.push_back(fmt::format("{} {} (removed)", key_of(pointer), value.dump()));
  return changes;
}

}  // namespace

int stage_main(int argc, char** argv, const std::string& stage_name, const StageRun& run) {
  keep_freed_memory_for_reuse();
  logging::set_log_prefix(stage_name);
  io::install_cleanup_signal_handlers();
  try {
    const auto& stage = pipeline::stage_info(stage_name);
    Options options;
    if (!parse_options(argc, argv, stage, options)) return 0;
    if (options.print_dag) {  // the same from every stage: the registry's main pipeline
      std::cout << pipeline::main_pipeline_make_rules();
      return 0;
    }
    if (options.describe) {
      const nlohmann::json description = {{"name", stage.name},         {"version", stage.version},
                                          {"sections", stage.sections}, {"inputs", stage.inputs},
                                          {"artifact", stage.artifact}, {"schema", stage.schema}};
      std::cout << description.dump() << "\n";
      return 0;
    }
    // The whole file is validated, not only this stage's sections, so that a bad key anywhere
    // stops the pipeline before any stage writes.
    auto config = pipeline::load_config(options.config_path);
    if (!options.print_value.empty()) {
      print_value_lines(config.effective_value(options.print_value),
                        options.config_path + ": " + options.print_value);
      return 0;
    }
    if (options.print_base) {
      const auto base = config::base_config_path(options.config_path);
      if (!base.empty()) print_value_lines(base, options.config_path + ": extends");
      return 0;
    }
    if (options.print_slice) {
      std::cout << config.canonical_slice(stage.sections) << "\n";
      return 0;
    }
    if (options.print_slices) {  // one process for all stages: `make status` in well under 2 s
      // A line "NAME<tab><marker><first change> (and N more)" when there are changes.
      const auto print_first = [](const std::string& name, char marker,
                                  const std::vector<std::string>& changes) {
        if (changes.empty()) return;
        std::cout << name << '\t' << marker << changes.front()
                  << (changes.size() > 1 ? fmt::format(" (and {} more)", changes.size() - 1)
                                         : std::string())
                  << "\n";
      };
      for (const auto& name : pipeline::main_pipeline_stages()) {
        std::string slice;
        try {
          slice = config.canonical_slice(pipeline::stage_info(name).sections);
        } catch (const ConfigError& error) {
          std::cout << name << "\t!" << error.what() << "\n";
        }
        // With --artifacts: the keys whose values changed since the stamp (first), then the
        // slice, then the files the stage read by path that changed since it ran.
        const std::filesystem::path run_dir = options.artifact_dir;
        const auto artifact = run_dir / pipeline::stage_info(name).artifact;
        if (!slice.empty() && !run_dir.empty())
          print_first(name, '^',
                      slice_changes(artifact, run_dir / ".stamps" / (name + ".slice"), slice));
        if (!slice.empty()) std::cout << name << '\t' << slice << "\n";
        if (!run_dir.empty()) print_first(name, '~', io::artifact_input_changes(artifact));
      }
      return 0;
    }
    if (options.print_resources) {  // for schedulers: what to ask for (docs/cluster.md)
      const int shard_count = options.stage_options.count("shard")
                                  ? parse_shard(options.stage_options["shard"]).count
                                  : 1;
      const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
      nlohmann::json printed = {
          {"stage", stage.name}, {"threads", threads}, {"shard_count", shard_count}};
      if (const auto estimate =
              pipeline::estimate_stage_resources(stage.name, config, threads, shard_count)) {
        printed["memory_bytes"] = estimate->memory_bytes;
        printed["disk_bytes"] = estimate->disk_bytes;
        printed["seconds"] = estimate->seconds > 0 ? nlohmann::json(estimate->seconds) : nullptr;
        printed["basis"] = estimate->basis;
      }
      std::cout << printed.dump() << "\n";
      return 0;
    }
    fft::set_threads(options.threads);
    if (options.threads > 0) omp_set_num_threads(options.threads);
    const std::filesystem::path artifact_dir =
        options.artifact_dir.empty() ? std::filesystem::path("artifacts") / config.name()
                                     : std::filesystem::path(options.artifact_dir);
    // Shards of one stage run side by side; anything else has the run to itself.
    const bool sharded =
        options.stage_options.count("shard") > 0 || options.stage_options.count("directions") > 0;
    io::ensure_writable_directory(artifact_dir);
    // Before any work: does this stage, and what runs after it, fit this machine?
    if (options.stage_options.count("directions") == 0) {
      const int shard_count = options.stage_options.count("shard")
                                  ? parse_shard(options.stage_options["shard"]).count
                                  : 1;
      pipeline::check_resources(stage.name, config, artifact_dir.string(),
                                options.threads > 0 ? options.threads : omp_get_max_threads(),
                                shard_count, /*self_only=*/sharded, options.force);
    }
    const io::RunDirectoryLock lock(
        artifact_dir,
        sharded ? io::RunDirectoryLock::Mode::shared : io::RunDirectoryLock::Mode::exclusive,
        !options.no_wait, fmt::format("lwir-{} (pid {})", stage.name, getpid()));
    StageContext context(stage, std::move(config), artifact_dir);
    context.set_options(options.stage_options);
    const auto artifact = context.output_path(stage.artifact);
    const std::string identity_before = io::artifact_identity(artifact);
    // Tests see the stage running, holding the run's lock, for as long as they need.
    hold_point("LWIR_HOLD_AT_START");
    run(context);
    context.commit_side_outputs();
    // The main artifact as this run left it, for make's staleness check (a shard, --directions
    // or --input run leaves it alone and records nothing).
    if (const auto identity = io::artifact_identity(artifact);
        !identity.empty() && identity != identity_before)
      io::record_artifact_identity(artifact_dir, stage.name, artifact);
    return 0;
  } catch (const ConfigError& error) {
    logging::log_error("{}", error.what());
    return 2;
  } catch (const std::bad_alloc&) {
    logging::log_error("out of memory");
    return 1;
  } catch (const std::exception& error) {
    logging::log_error("{}", error.what());
    return 1;
  }
}

}  // namespace lwir::cli
