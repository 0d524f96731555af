#include "common/cli/stage_context.h"

#include <fmt/format.h>

#include <optional>

#include "common/core/errors.h"
#include "common/io/hdf5_file.h"
#include "common/io/run_directory.h"

namespace lwir::cli {

StageContext::StageContext(const pipeline::StageInfo& stage, config::RunConfig config,
                           std::filesystem::path artifact_dir)
    : stage_(stage), config_(std::move(config)), artifact_dir_(std::move(artifact_dir)) {}

std::filesystem::path StageContext::output_path(const std::string& file_name) const {
  return artifact_dir_ / file_name;
}

std::filesystem::path StageContext::side_output(const std::string& file_name) {
  side_outputs_.push_back(
      std::make_unique<io::AtomicFile>(output_path(file_name), io::Durability::rename_only));
  return side_outputs_.back()->temporary_path();
}

void StageContext::commit_side_outputs() {
  for (auto& side_output : side_outputs_) side_output->commit();
  side_outputs_.clear();
}

config::ConfigNode StageContext::section(const std::string& name) {
  if (std::find(stage_.sections.begin(), stage_.sections.end(), name) == stage_.sections.end())
    throw InternalError(
        fmt::format("stage {} reads section {} without declaring it", stage_.name, name));
  return config_.section(name, "stage " + stage_.name);
}

io::InputArtifact StageContext::open_input(const std::string& upstream_stage) {
  if (std::find(stage_.inputs.begin(), stage_.inputs.end(), upstream_stage) == stage_.inputs.end())
    throw InternalError(
        fmt::format("stage {} reads {} without declaring it", stage_.name, upstream_stage));
  const auto& upstream = pipeline::stage_info(upstream_stage);
  const std::string path = output_path(upstream.artifact).string();
  auto input = io::open_input_artifact(path, upstream.name, upstream.schema,
                                       config_.slice_sha256(upstream.sections),
                                       config_.canonical_slice(upstream.sections));
  check_and_add_lineage(input.record());
  inputs_.push_back(input.record());
  return input;
}

void StageContext::check_and_add_lineage(const io::InputRecord& input) {
  auto claims = input.lineage;
  claims[input.stage] = input.data_sha256;
  for (const auto& [ancestor, data_sha256] : claims) {
    const auto earlier = lineage_.find(ancestor);
    if (earlier == lineage_.end() || earlier->second.data_sha256 == data_sha256) continue;
    // Which one is stale: the one that disagrees with the ancestor's artifact now in the run.
    const auto& info = pipeline::stage_info(ancestor);
    std::string current;
    try {
      current = io::Hdf5File::open_read_only(output_path(info.artifact).string())
                    .string_attribute("/", "data_sha256");
    } catch (const std::exception&) {
    }
    const auto short_hash = [](const std::string& hash) { return hash.substr(0, 12); };
    std::string verdict;
    if (current == data_sha256)
      verdict = fmt::format("{} is the stale one: rerun stage {}", earlier->second.input_path,
                            earlier->second.input_stage);
    else if (current == earlier->second.data_sha256)
      verdict = fmt::format("{} is the stale one: rerun stage {}", input.path, input.stage);
    else
      verdict = fmt::format("rerun the stages from {} on", ancestor);
    throw RuntimeError(fmt::format(
        "{}: inputs from different versions of {}: {} was made from {} {} and {} from {} {}; {} "
        "(`make -f Makefile.pipeline CONFIG={} ARTIFACTS={}` reruns what is stale)",
        stage_.name, info.artifact, earlier->second.input_path, info.artifact,
        short_hash(earlier->second.data_sha256), input.path, info.artifact, short_hash(data_sha256),
        verdict, config_.file_path(), artifact_dir_.string()));
  }
  for (const auto& [ancestor, data_sha256] : claims)
    lineage_.try_emplace(ancestor, LineageClaim{data_sha256, input.path, input.stage});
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

namespace {

std::filesystem::path resolved(const std::filesystem::path& path) {
  std::error_code error;
  const auto canonical = std::filesystem::weakly_canonical(std::filesystem::absolute(path), error);
  return error ? std::filesystem::absolute(path).lexically_normal() : canonical;
}

// The nearest folder at or above `path` (resolved) that holds a run's marks (.stamps/ or .lock,
// which every run directory of this pipeline has), if any.
std::optional<std::filesystem::path> enclosing_run(const std::filesystem::path& path) {
  std::error_code error;
  for (auto folder = path; !folder.empty(); folder = folder.parent_path()) {
    if (std::filesystem::is_directory(folder / ".stamps", error) ||
        std::filesystem::exists(folder / ".lock", error))
      return folder;
    if (folder == folder.root_path()) break;
  }
  return std::nullopt;
}

// Refuses an output inside another run's directory, whose artifacts it could replace.
void refuse_other_run(const std::string& option, const std::filesystem::path& path,
                      const std::filesystem::path& target, const std::filesystem::path& own_run) {
  const auto run = enclosing_run(target);
  if (run && *run != resolved(own_run))
    throw ConfigError(fmt::format(
        "--{} {}: lies in the run directory {} of another run, whose artifacts it could "
        "replace; choose a folder outside every run directory",
        option, path.string(), run->string()));
}

}  // namespace

std::filesystem::path StageContext::option_output_file(const std::string& name,
                                                       const std::string& schema) {
  const std::filesystem::path path = option(name);
  if (path.empty() || path.filename().empty() || std::filesystem::is_directory(path))
    throw ConfigError(
        fmt::format("--{} {}: must name a file, not a directory", name, path.string()));
  const auto target = resolved(path);
  refuse_other_run(name, path, target.parent_path(), artifact_dir_);
  if (target.parent_path() == resolved(artifact_dir_))
    for (const auto& stage : pipeline::all_stages())
      if (target.filename() == stage.artifact)
        throw ConfigError(fmt::format(
            "--{} {}: that is the {} artifact of this run ({}); choose another file name", name,
            path.string(), stage.name, artifact_dir_.string()));
  if (std::filesystem::is_regular_file(target)) {
    std::string existing;
    try {
      existing = io::Hdf5File::open_read_only(target.string()).string_attribute("/", "schema");
    } catch (const std::exception&) {
      throw ConfigError(
          fmt::format("--{} {}: exists and is not a {} file of this project; not overwriting it",
                      name, path.string(), schema));
    }
    if (existing != schema)
      throw ConfigError(
          fmt::format("--{} {}: exists and holds a {} artifact, not {}; not overwriting it", name,
                      path.string(), existing, schema));
  }
  try {
    io::ensure_writable_directory(target.parent_path());
  } catch (const RuntimeError& error) {
    throw RuntimeError(
        fmt::format("--{} {}: cannot be written there: {}", name, path.string(), error.what()));
  }
  return path;
}

std::filesystem::path StageContext::option_output_directory(const std::string& name) {
  const std::filesystem::path path = option(name);
  if (resolved(path) == resolved(artifact_dir_))
    throw ConfigError(fmt::format(
        "--{} {}: that is this run's own directory, whose artifacts it would replace; choose "
        "another directory",
        name, path.string()));
  refuse_other_run(name, path, resolved(path), artifact_dir_);
  if (std::filesystem::exists(path) && !std::filesystem::is_directory(path))
    throw ConfigError(fmt::format("--{} {}: exists and is not a directory", name, path.string()));
  return path;
}

io::Provenance StageContext::provenance() const {
  std::map<std::string, std::string> lineage;
  for (const auto& [ancestor, claim] : lineage_) lineage[ancestor] = claim.data_sha256;
  return io::Provenance{stage_.name,
                        stage_.version,
                        stage_.schema,
                        config_.file_path(),
                        config_.canonical_slice(stage_.sections),
                        config_.slice_sha256(stage_.sections),
                        inputs_,
                        lineage};
}

}  // namespace lwir::cli
