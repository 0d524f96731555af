#include "common/cli/stage_main.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <malloc.h>
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "common/cli/log.h"
#include "common/core/code_version.h"
#include "common/core/errors.h"
#include "common/core/library_versions.h"
#include "common/fft/fft.h"

namespace lwir::cli {
namespace {

struct Options {
  std::string config_path = "configs/demo.json";
  std::string artifact_dir;  // default artifacts/<run name>
  int threads = 0;
  bool print_slice = false;
  bool describe = false;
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
      "usage: lwir-{0} [--config FILE] [--artifacts DIR] [--threads N]\n"
      "       lwir-{0} --print-slice [--config FILE]\n"
      "       lwir-{0} --describe | --version | --help\n\n"
      "  --config FILE    run config (default configs/demo.json)\n"
      "  --artifacts DIR  where artifacts of this run live (default artifacts/<config name>)\n"
      "  --threads N      worker threads (default: all cores)\n"
      "  --print-slice    print the canonical JSON of the config sections this stage reads\n"
      "                   ({2}) after validating the whole config, and exit\n"
      "  --describe       print the stage's sections, inputs and outputs as JSON\n{5}\n"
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
        if (used != value.size() || options.threads < 0) throw std::invalid_argument(value);
      } catch (const std::exception&) {
        throw ConfigError(fmt::format("--threads: '{}' is not a non-negative integer", value));
      }
    } else if (argument == "--print-slice") {
      options.print_slice = true;
    } else if (argument.rfind("--", 0) == 0 &&
               std::any_of(stage.options.begin(), stage.options.end(),
                           [&](const auto& option) { return "--" + option.first == argument; })) {
      options.stage_options[argument.substr(2)] = require_value(argc, argv, i);
    } else {
      throw ConfigError(fmt::format("unknown option '{}' (see --help)", argument));
    }
  }
  return true;
}

}  // namespace

StageContext::StageContext(const pipeline::StageInfo& stage, config::RunConfig config,
                           std::filesystem::path artifact_dir)
    : stage_(stage), config_(std::move(config)), artifact_dir_(std::move(artifact_dir)) {}

std::filesystem::path StageContext::output_path(const std::string& file_name) const {
  return artifact_dir_ / file_name;
}

config::ConfigNode StageContext::section(const std::string& name) {
  if (std::find(stage_.sections.begin(), stage_.sections.end(), name) == stage_.sections.end())
    throw std::logic_error(
        fmt::format("stage {} reads section {} without declaring it", stage_.name, name));
  return config_.section(name, "stage " + stage_.name);
}

io::InputArtifact StageContext::open_input(const std::string& upstream_stage) {
  if (std::find(stage_.inputs.begin(), stage_.inputs.end(), upstream_stage) == stage_.inputs.end())
    throw std::logic_error(
        fmt::format("stage {} reads {} without declaring it", stage_.name, upstream_stage));
  const auto& upstream = pipeline::stage_info(upstream_stage);
  const std::string path = output_path(upstream.artifact).string();
  auto input = io::open_input_artifact(path, upstream.name, upstream.schema,
                                       config_.slice_sha256(upstream.sections),
                                       config_.canonical_slice(upstream.sections));
  inputs_.push_back(input.record());
  return input;
}

io::InputArtifact StageContext::open_run_input(const std::string& config_file,
                                               const std::filesystem::path& run_artifact_dir,
                                               const std::string& stage) {
  const auto run_config = pipeline::load_config(config_file);
  const auto& info = pipeline::stage_info(stage);
  auto input = io::open_input_artifact((run_artifact_dir / info.artifact).string(), info.name,
                                       info.schema, run_config.slice_sha256(info.sections),
                                       run_config.canonical_slice(info.sections));
  inputs_.push_back(input.record());
  return input;
}

std::string StageContext::option(const std::string& name) const {
  const auto found = options_.find(name);
  return found == options_.end() ? std::string() : found->second;
}

io::Provenance StageContext::provenance() const {
  return io::Provenance{stage_.name,
                        stage_.version,
                        stage_.schema,
                        config_.file_path(),
                        config_.canonical_slice(stage_.sections),
                        config_.slice_sha256(stage_.sections),
                        inputs_};
}

void keep_freed_memory_for_reuse() {
  // Frame-sized buffers (a 640 x 512 RGB float image is 3.9 MB) are above glibc's default mmap
  // threshold, so every batch would map fresh pages and fault them in again; page faults cost
  // as much as the JPEG decoding on this class of VM. Heap them, and keep freed heap for reuse.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

int stage_main(int argc, char** argv, const std::string& stage_name, const StageRun& run) {
  keep_freed_memory_for_reuse();
  set_log_prefix(stage_name);
  io::install_cleanup_signal_handlers();
  try {
    const auto& stage = pipeline::stage_info(stage_name);
    Options options;
    if (!parse_options(argc, argv, stage, options)) return 0;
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
    if (options.print_slice) {
      std::cout << config.canonical_slice(stage.sections) << "\n";
      return 0;
    }
    fft::set_threads(options.threads);
    if (options.threads > 0) omp_set_num_threads(options.threads);
    const std::filesystem::path artifact_dir =
        options.artifact_dir.empty() ? std::filesystem::path("artifacts") / config.name()
                                     : std::filesystem::path(options.artifact_dir);
    StageContext context(stage, std::move(config), artifact_dir);
    context.set_options(options.stage_options);
    run(context);
    return 0;
  } catch (const ConfigError& error) {
    log_error("{}", error.what());
    return 2;
  } catch (const std::bad_alloc&) {
    log_error("out of memory");
    return 1;
  } catch (const std::exception& error) {
    log_error("{}", error.what());
    return 1;
  }
}

}  // namespace lwir::cli
