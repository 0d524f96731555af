#pragma once
// What a stage's function is handed by the main wrapper (cli::stage_main): its config sections,
// its run directory, the upstream artifacts it opens (checked against the config slice and each
// other's lineage), its side outputs (moved into place only after success), its options and the
// provenance of what it writes.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/config/run_config.h"
#include "common/io/artifact.h"
#include "common/io/atomic_file.h"
#include "common/pipeline/stage_registry.h"

namespace lwir::cli {

class StageContext {
 public:
  StageContext(const pipeline::StageInfo& stage, config::RunConfig config,
               std::filesystem::path artifact_dir);

  const pipeline::StageInfo& stage() const { return stage_; }
  config::RunConfig& config() { return config_; }
  const std::filesystem::path& artifact_dir() const { return artifact_dir_; }
  // A file of this run: artifacts/<run>/<file_name>.
  std::filesystem::path output_path(const std::string& file_name) const;
  // Where to write a side output of this run (a preview, a plot, the GDSII): a temporary that
  // appears as artifacts/<run>/<file_name> only after the stage has succeeded, i.e. after its
  // main artifact is in place; a failed or killed stage leaves none of them.
  std::filesystem::path side_output(const std::string& file_name);
  // Moves the side outputs into place (stage_main, after the stage returned).
  void commit_side_outputs();
  // A config section of this stage, as a node to parse (must be one of stage().sections).
  config::ConfigNode section(const std::string& name);
  // A section read by its parser (ConfigNode& -> config struct), e.g.
  // parse("noise", recon::parse_noise_config), for stages that need only the parsed values.
  template <class Parser>
  auto parse(const std::string& name, Parser&& parser) {
    auto node = section(name);
    return parser(node);
  }

  // Opens the artifact of an upstream stage and checks it was made from this config's slice,
  // and that it agrees with the inputs opened before about every common ancestor (the same F
  // behind Fstar.h5 and F.h5); a RuntimeError names both files and the stage to rerun.
  io::InputArtifact open_input(const std::string& upstream_stage);
  // Opens `stage`'s artifact of another run (its config file and artifact directory), checked
  // against that run's config slice as open_input does; for studies that compare runs.
  io::InputArtifact open_run_input(const std::string& config_file,
                                   const std::filesystem::path& run_artifact_dir,
                                   const std::string& stage);
  // Provenance for this stage's outputs, listing every input opened so far.
  io::Provenance provenance() const;
  // A stage-specific option's value, or "" when not given.
  std::string option(const std::string& name) const;
  // The file that option `name` names for this stage to write (kirchhoff-sim --output), checked
  // before any work: a ConfigError (exit 2) when it is a directory, names the main artifact of
  // any stage in this run's directory, or is an existing artifact of a schema other than
  // `schema`; its directory is created and probed for writing (RuntimeError naming the reason).
  std::filesystem::path option_output_file(const std::string& name, const std::string& schema);
  // The directory that option `name` names for this stage's outputs (reconstruct --output):
  // refused (ConfigError) when it is this run's own directory, whose artifacts it would replace.
  std::filesystem::path option_output_directory(const std::string& name);
  void set_options(std::map<std::string, std::string> options) { options_ = std::move(options); }

 private:
  const pipeline::StageInfo& stage_;
  config::RunConfig config_;
  std::filesystem::path artifact_dir_;
  // Which input said what about each ancestor (the first input that named it).
  struct LineageClaim {
    std::string data_sha256, input_path, input_stage;
  };
  void check_and_add_lineage(const io::InputRecord& input);

  std::vector<io::InputRecord> inputs_;
  std::map<std::string, LineageClaim> lineage_;
  std::map<std::string, std::string> options_;
  std::vector<std::unique_ptr<io::AtomicFile>> side_outputs_;
};

}  // namespace lwir::cli
