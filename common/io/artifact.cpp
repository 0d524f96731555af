#include "common/io/artifact.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>

#include "common/core/code_version.h"
#include "common/core/errors.h"
#include "common/core/sha256.h"
#include "common/io/input_files.h"
#include "common/io/library_versions.h"

namespace lwir::io {
namespace {

// Initialised during static initialisation, i.e. as the process starts: an artifact's
// run_seconds is the wall time of the process that wrote it.
const auto process_start = std::chrono::steady_clock::now();

std::string dataset_hash_line(const std::string& name, const std::string& type, const Shape& shape,
                              const void* bytes, std::size_t size) {
  Sha256 hash;
  hash.update(bytes, size);
  return fmt::format("{} {} [{}] {}", name, type, fmt::join(shape, ","), hash.hex_digest());
}

std::string combine_hash_lines(std::vector<std::string> lines) {
  std::sort(lines.begin(), lines.end());
  Sha256 hash;
  for (const auto& line : lines) {
    hash.update(line);
    hash.update("\n");
  }
  return hash.hex_digest();
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

std::string absolute_dataset_name(const std::string& name) {
  return name.empty() || name.front() != '/' ? "/" + name : name;
}

// The JSON path of the first non-finite number in `value` ("table.points[3].mtf50"), or "".
std::string non_finite_number(const nlohmann::json& value, const std::string& path) {
  if (value.is_number_float() && !std::isfinite(value.get<double>())) return path;
  if (value.is_object())
    for (const auto& [key, item] : value.items())
      if (auto found = non_finite_number(item, path + "." + key); !found.empty()) return found;
  if (value.is_array())
    for (std::size_t k = 0; k < value.size(); ++k)
      if (auto found = non_finite_number(value[k], fmt::format("{}[{}]", path, k)); !found.empty())
        return found;
  return "";
}

}  // namespace

ArtifactWriter::ArtifactWriter(const std::string& final_path, Provenance provenance)
    : atomic_(final_path),
      provenance_(std::move(provenance)),
      file_(Hdf5File::create(atomic_.temporary_path().string())) {}

template <class T>
void ArtifactWriter::write(const std::string& dataset, const std::vector<T>& data,
                           const Shape& shape, const DatasetOptions& options) {
  const std::string name = absolute_dataset_name(dataset);
  // A number the schema promises is a number: refuse NaN and inf before they reach a reader.
  if constexpr (std::is_floating_point_v<T>) {
    std::size_t bad = 0, first = 0;
    for (std::size_t k = 0; k < data.size(); ++k)
      if (!std::isfinite(data[k]) && !(options.nan_means_missing && std::isnan(data[k])))
        if (bad++ == 0) first = k;
    if (bad > 0)
      throw RuntimeError(fmt::format(
          "{}: dataset {}: {} of {} values are NaN or infinite (the first at index {}, {}); a "
          "computation upstream failed; nothing written",
          atomic_.final_path().string(), name, bad, data.size(), first, data[first]));
  }
  file_.write(name, data, shape, options);
  dataset_hashes_.emplace_back(
      name, dataset_hash_line(name, type_name<T>(), shape, data.data(), sizeof(T) * data.size()));
}

void ArtifactWriter::commit() {
  // The files read by path, as dependencies by content (common/io/input_files.h).
  if (const auto manifest = noted_input_files(); !manifest.is_null()) {
    const std::string text = manifest.dump();
    write("/input_files", std::vector<std::uint8_t>(text.begin(), text.end()), {text.size()});
  }
  std::vector<std::string> lines;
  for (const auto& entry : dataset_hashes_) lines.push_back(entry.second);
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& input : provenance_.inputs)
    inputs.push_back({{"stage", input.stage},
                      {"path", input.path},
                      {"data_sha256", input.data_sha256},
                      {"config_sha256", input.config_sha256}});
  file_.set_attribute("/", "stage", provenance_.stage);
  file_.set_attribute("/", "stage_version", provenance_.stage_version);
  file_.set_attribute("/", "schema", provenance_.schema);
  file_.set_attribute("/", "config_file", provenance_.config_file);
  file_.set_attribute("/", "config_slice", provenance_.config_slice);
  file_.set_attribute("/", "config_sha256", provenance_.config_sha256);
  file_.set_attribute("/", "inputs", inputs.dump());
  file_.set_attribute("/", "lineage", nlohmann::json(provenance_.lineage).dump());
  file_.set_attribute("/", "code_version", code_version());
  file_.set_attribute("/", "library_versions", library_versions().dump());
  file_.set_attribute("/", "created_utc", utc_now());
  file_.set_attribute(
      "/", "run_seconds",
      std::chrono::duration<double>(std::chrono::steady_clock::now() - process_start).count());
  file_.set_attribute("/", "data_sha256", combine_hash_lines(lines));
  file_.flush();
  file_.close();
  atomic_.commit();
}

std::string artifact_data_sha256(const Hdf5File& file) {
  std::vector<std::string> lines;
  for (const auto& name : file.dataset_names()) {
    const auto bytes = file.read_bytes(name);
    lines.push_back(dataset_hash_line(name, file.element_type_name(name), file.shape(name),
                                      bytes.data(), bytes.size()));
  }
  return combine_hash_lines(lines);
}

InputArtifact open_input_artifact(const std::string& path, const std::string& expected_stage,
                                  const std::string& expected_schema,
                                  const std::string& expected_config_sha256,
                                  const std::string& expected_config_slice) {
  Hdf5File file = Hdf5File::open_read_only(path);
  const auto attribute = [&](const char* name) {
    if (!file.has_attribute("/", name))
      throw RuntimeError(
          fmt::format("{}: not a lensless-lwir artifact (no '{}' attribute)", path, name));
    return file.string_attribute("/", name);
  };
  const std::string stage = attribute("stage");
  if (stage != expected_stage)
    throw RuntimeError(
        fmt::format("{}: made by stage '{}', expected stage '{}'", path, stage, expected_stage));
  const std::string schema = attribute("schema");
  if (schema != expected_schema)
    throw RuntimeError(fmt::format("{}: schema '{}', this code reads '{}'; rerun stage {}", path,
                                   schema, expected_schema, expected_stage));
  const std::string config_sha256 = attribute("config_sha256");
  if (config_sha256 != expected_config_sha256)
    throw RuntimeError(
        fmt::format("{}: made from a different config (provenance mismatch); rerun stage {}.\n"
                    "  artifact's slice: {}\n  current slice:    {}",
                    path, expected_stage, attribute("config_slice"), expected_config_slice));
  const std::string recorded = attribute("data_sha256");
  const std::string actual = artifact_data_sha256(file);
  if (recorded != actual)
    throw RuntimeError(fmt::format(
        "{}: corrupt artifact: its datasets hash to {}, but it records {}; rerun stage {}", path,
        actual, recorded, expected_stage));
  InputRecord record{stage, path, recorded, config_sha256, {}};
  if (file.has_attribute("/", "lineage")) {
    try {
      record.lineage = nlohmann::json::parse(file.string_attribute("/", "lineage"))
                           .get<std::map<std::string, std::string>>();
    } catch (const nlohmann::json::exception& error) {
      throw RuntimeError(fmt::format("{}: unreadable lineage attribute ({}); rerun stage {}", path,
                                     error.what(), expected_stage));
    }
  }
  return InputArtifact(std::move(file), std::move(record));
}

template <class T>
Array<T> InputArtifact::read(const std::string& dataset, const Shape& expected) const {
  if (!file_.exists(dataset))
    throw RuntimeError(fmt::format("{}: missing dataset {}", file_.path(), dataset));
  const Shape shape = file_.shape(dataset);
  bool matches = shape.size() == expected.size();
  for (std::size_t i = 0; matches && i < shape.size(); ++i)
    matches = expected[i] == 0 || expected[i] == shape[i];
  if (!matches)
    throw RuntimeError(fmt::format("{}: {}: shape [{}], expected [{}] (0 = any)", file_.path(),
                                   dataset, fmt::join(shape, ", "), fmt::join(expected, ", ")));
  return file_.read<T>(dataset);
}

#define LWIR_INSTANTIATE_ARTIFACT(T)                                                              \
  template void ArtifactWriter::write<T>(const std::string&, const std::vector<T>&, const Shape&, \
                                         const DatasetOptions&);                                  \
  template Array<T> InputArtifact::read<T>(const std::string&, const Shape&) const;
LWIR_INSTANTIATE_ARTIFACT(std::uint8_t)
LWIR_INSTANTIATE_ARTIFACT(std::int32_t)
LWIR_INSTANTIATE_ARTIFACT(std::int64_t)
LWIR_INSTANTIATE_ARTIFACT(std::uint64_t)
LWIR_INSTANTIATE_ARTIFACT(float)
LWIR_INSTANTIATE_ARTIFACT(double)
#undef LWIR_INSTANTIATE_ARTIFACT

std::string InputArtifact::created_utc() const {
  return file_.string_attribute("/", "created_utc");
}

double InputArtifact::run_seconds() const {
  return file_.has_attribute("/", "run_seconds") ? file_.double_attribute("/", "run_seconds")
                                                 : std::numeric_limits<double>::quiet_NaN();
}

void write_json_attribute(ArtifactWriter& writer, const std::string& name,
                          const nlohmann::json& document) {
  // JSON has no NaN (nlohmann writes null): a non-finite number is refused, naming its key.
  if (const auto where = non_finite_number(document, name); !where.empty())
    throw RuntimeError(
        fmt::format("{}: attribute {}: a number is NaN or infinite at {}; nothing "
                    "written",
                    writer.final_path().string(), name, where));
  const std::string text = document.dump();
  writer.file().set_attribute("/", name, text);
  // Also as a dataset, so that the artifact's data hash covers the document (an artifact of
  // attributes alone hashed to the hash of nothing) and a reader gets the checked copy.
  writer.write("/" + name, std::vector<std::uint8_t>(text.begin(), text.end()), {text.size()});
}

void write_json_artifact(const std::string& path, const Provenance& provenance,
                         const std::string& name, const nlohmann::json& document) {
  ArtifactWriter writer(path, provenance);
  write_json_attribute(writer, name, document);
  writer.commit();
}

nlohmann::json read_json_value(const InputArtifact& input, const std::string& name) {
  const auto& path = input.record().path;
  const std::string dataset = "/" + name;
  const bool as_dataset = input.file().exists(dataset);
  if (!as_dataset && !input.file().has_attribute("/", name))
    throw RuntimeError(fmt::format("{}: has no attribute '{}'", path, name));
  try {
    if (as_dataset) {  // covered by the data hash that open_input_artifact verified
      const auto bytes = input.read<std::uint8_t>(dataset, {0}).data;
      return nlohmann::json::parse(std::string(bytes.begin(), bytes.end()));
    }
    return nlohmann::json::parse(input.file().string_attribute("/", name));
  } catch (const nlohmann::json::exception& error) {
    throw RuntimeError(
        fmt::format("{}: attribute '{}' is not JSON ({})", path, name, error.what()));
  }
}

nlohmann::json read_json_attribute(const InputArtifact& input, const std::string& name,
                                   const std::vector<std::string>& required) {
  const auto& path = input.record().path;
  const auto document = read_json_value(input, name);
  if (!document.is_object())
    throw RuntimeError(fmt::format("{}: attribute '{}' is not a JSON object", path, name));
  for (const auto& key : required)
    if (!document.contains(key))
      throw RuntimeError(fmt::format("{}: attribute '{}' lacks key '{}'", path, name, key));
  return document;
}

std::optional<std::string> recorded_config_slice(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  try {
    const auto file = Hdf5File::open_read_only(path.string());
    if (!file.has_attribute("/", "config_slice")) return std::nullopt;
    return file.string_attribute("/", "config_slice");
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace lwir::io
