#pragma once
// Pipeline artifacts: HDF5 files that appear atomically and carry their provenance on the root
// group, and a reader that refuses inputs from another config, stage or a corrupt file.
// Attribute names are documented in docs/artifacts.md.
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/io/atomic_file.h"
#include "common/io/hdf5_file.h"

namespace lwir::io {

// What an input artifact contributed to an output: recorded in the output's provenance.
struct InputRecord {
  std::string stage;
  std::string path;
  std::string data_sha256;
  std::string config_sha256;
  // The input's own lineage: the data hash of every artifact upstream of it, by stage.
  std::map<std::string, std::string> lineage;
};

// Provenance of an artifact: who made it, from which config slice and inputs, with what code.
struct Provenance {
  std::string stage;
  std::string stage_version;
  std::string schema;  // e.g. "ura/1": what readers check
  std::string config_file;
  std::string config_slice;  // canonical JSON
  std::string config_sha256;
  std::vector<InputRecord> inputs;
  // Every artifact upstream of this one, by stage: the inputs and their lineages (attribute
  // `lineage`), so that a later stage can tell when two of its inputs come from different
  // versions of a common ancestor.
  std::map<std::string, std::string> lineage;
};

// Writes an HDF5 artifact under a temporary name; commit() adds provenance and the data hash,
// closes the file and renames it into place. Destroyed without commit, it leaves nothing.
class ArtifactWriter {
 public:
  ArtifactWriter(const std::string& final_path, Provenance provenance);
  Hdf5File& file() { return file_; }
  const std::filesystem::path& final_path() const { return atomic_.final_path(); }

  // Writes a dataset and folds it into the artifact's data hash.
  template <class T>
  void write(const std::string& dataset, const std::vector<T>& data, const Shape& shape,
             const DatasetOptions& options = {});

  void commit();

 private:
  AtomicFile atomic_;
  Provenance provenance_;
  Hdf5File file_;
  std::vector<std::pair<std::string, std::string>> dataset_hashes_;
};

// An opened input artifact whose stage, schema and config slice were checked.
class InputArtifact {
 public:
  InputArtifact(Hdf5File file, InputRecord record) : file_(std::move(file)), record_(record) {}
  const Hdf5File& file() const { return file_; }
  const InputRecord& record() const { return record_; }
  // From its provenance: when it was made, and how long its stage ran (NaN for artifacts made
  // before run times were recorded).
  std::string created_utc() const;
  double run_seconds() const;

  // Reads a dataset and checks element type (exact) and shape (0 in `expected` = any extent).
  template <class T>
  Array<T> read(const std::string& dataset, const Shape& expected) const;

 private:
  Hdf5File file_;
  InputRecord record_;
};

// Opens `path`, checks that it was made by `expected_stage` with schema `expected_schema` from the
// config slice whose hash is `expected_config_sha256`, and that its datasets match the recorded
// data hash. Failures are RuntimeErrors that say what differs and what to rerun.
InputArtifact open_input_artifact(const std::string& path, const std::string& expected_stage,
                                  const std::string& expected_schema,
                                  const std::string& expected_config_sha256,
                                  const std::string& expected_config_slice);

// The config slice `path` was made from (its `config_slice` attribute), without checking anything
// else; nullopt when the file is missing or does not record one.
std::optional<std::string> recorded_config_slice(const std::filesystem::path& path);

// A JSON document stored as a root attribute (the `table` of mtf.h5, misalignment.h5,
// design_study.h5 and mtf_study.h5, the `manifest` of kaist_synth.h5; docs/artifacts.md).
void write_json_attribute(ArtifactWriter& writer, const std::string& name,
                          const nlohmann::json& document);
// An artifact that is that one document and its provenance (no datasets), written atomically.
void write_json_artifact(const std::string& path, const Provenance& provenance,
                         const std::string& name, const nlohmann::json& document);
// Reads any JSON value stored as a root attribute; a RuntimeError names the file and the attribute
// when it is missing or not JSON.
nlohmann::json read_json_value(const InputArtifact& input, const std::string& name);
// Reads it back and checks that it is a JSON object holding every key in `required`; a
// RuntimeError names the file, the attribute and what is wrong.
nlohmann::json read_json_attribute(const InputArtifact& input, const std::string& name,
                                   const std::vector<std::string>& required);

// SHA-256 over the artifact's datasets: sha256 of the sorted lines "name type shape sha256(bytes)".
std::string artifact_data_sha256(const Hdf5File& file);

}  // namespace lwir::io
