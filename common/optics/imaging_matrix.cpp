#include "common/optics/imaging_matrix.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include "common/core/errors.h"
#include "common/core/hold_point.h"
#include "common/core/sha256.h"
#include "common/io/atomic_file.h"
#include "common/io/attribute_table.h"
#include "common/io/hdf5_file.h"
#include "common/logging/log.h"
#include "common/logging/progress.h"

namespace lwir::optics {

std::array<double, 2> direction_tangents(const CameraGeometry& geometry, std::size_t index) {
  const std::size_t r = std::size_t(geometry.width_cells());
  return {geometry.direction_tangent_x(double(index % r)),
          geometry.direction_tangent_y(double(index / r))};
}

std::size_t ColumnSet::done_count() const {
  std::size_t count = 0;
  for (auto flag : done) count += flag;
  return count;
}

namespace {

// F.h5's (and its shards' and column files') root attributes: one table, written and read alike.
struct FileAttributes {
  int cells_x = 0, cells_y = 0;
  double cell_pitch_um = 0, mask_distance_um = 0, gap_change_um = 0, mask_roll_deg = 0;
  double mask_offset_x_um = 0, mask_offset_y_um = 0, period_x_um = 0, period_y_um = 0;
  double band_limit_deg = 0, taper_start_deg = 0;
  int solid_angle_falloff = 0, shard_index = 0, shard_count = 0;
  std::string fft_wisdom_sha256;
};
using FileRow = io::AttributeRow<FileAttributes>;
const std::array<FileRow, 16> kFileAttributes{{
    {"cells_x", &FileAttributes::cells_x},
    {"cells_y", &FileAttributes::cells_y},
    {"cell_pitch_um", &FileAttributes::cell_pitch_um},
    {"mask_distance_um", &FileAttributes::mask_distance_um},
    {"gap_change_um", &FileAttributes::gap_change_um},
    {"mask_roll_deg", &FileAttributes::mask_roll_deg},
    {"mask_offset_x_um", &FileAttributes::mask_offset_x_um},
    {"mask_offset_y_um", &FileAttributes::mask_offset_y_um},
    {"period_x_um", &FileAttributes::period_x_um},
    {"period_y_um", &FileAttributes::period_y_um},
    {"band_limit_deg", &FileAttributes::band_limit_deg},
    {"taper_start_deg", &FileAttributes::taper_start_deg},
    {"solid_angle_falloff", &FileAttributes::solid_angle_falloff},
    {"shard_index", &FileAttributes::shard_index},
    {"shard_count", &FileAttributes::shard_count},
    {"fft_wisdom_sha256", &FileAttributes::fft_wisdom_sha256},
}};

// What a checkpoint's data hash covers: its directions, done flags and columns, in that order.
std::string checkpoint_data_sha256(const std::vector<std::uint64_t>& directions,
                                   const std::vector<std::uint8_t>& done,
                                   const std::vector<float>& columns) {
  Sha256 hash;
  hash.update(directions.data(), directions.size() * sizeof(std::uint64_t));
  hash.update(done.data(), done.size());
  hash.update(columns.data(), columns.size() * sizeof(float));
  return hash.hex_digest();
}

}  // namespace

std::string CheckpointPolicy::identity_string() const {
  if (identity.empty()) throw InternalError("a checkpoint policy without an identity");
  std::string joined;
  for (std::size_t k = 0; k < identity.size(); ++k) {
    const auto& part = identity[k];
    if (part.value.empty() || part.value.find(' ') != std::string::npos)
      throw InternalError("checkpoint identity '" + part.name + "' is empty or holds a space");
    joined += (k == 0 ? "" : " ") + part.value;
  }
  return joined;
}

std::string CheckpointPolicy::stale_path() const {
  std::filesystem::path stale(path);
  stale.replace_extension(".stale.h5");
  return stale.string();
}

namespace {

// What differs between a stored identity and the policy's: "code version 0.1.0+a (this run:
// 0.1.0+b)" for short values, "another config slice" for hashes.
std::string identity_difference(const std::string& stored, const CheckpointPolicy& policy) {
  std::vector<std::string> values;
  for (std::size_t start = 0; start <= stored.size();) {
    const std::size_t end = std::min(stored.find(' ', start), stored.size());
    values.push_back(stored.substr(start, end - start));
    start = end + 1;
  }
  if (values.size() != policy.identity.size()) return "an identity of another form";
  std::string differences;
  for (std::size_t k = 0; k < values.size(); ++k) {
    const auto& part = policy.identity[k];
    if (values[k] == part.value) continue;
    differences += differences.empty() ? "" : ", ";
    differences += part.value.size() < 40
                       ? fmt::format("{} {} (this run: {})", part.name, values[k], part.value)
                       : "another " + part.name;
  }
  return differences;
}

// Finished columns in a checkpoint file (0 when unreadable).
std::size_t done_columns(const std::string& path) {
  try {
    std::size_t count = 0;
    for (const auto flag : io::Hdf5File::open_read_only(path).read<std::uint8_t>("/done").data)
      count += flag != 0;
    return count;
  } catch (const std::exception&) {
    return 0;
  }
}

// Keeps a checkpoint of another identity aside, unless a stale file with at least as many
// columns is already there (a second mismatch must not replace hours of columns with minutes).
void keep_aside(const CheckpointPolicy& policy, const std::string& difference) {
  const std::string stale = policy.stale_path();
  const std::size_t columns = done_columns(policy.path);
  if (std::filesystem::exists(stale) && done_columns(stale) >= columns) {
    std::filesystem::remove(policy.path);
    logging::log_warning(
        "{}: checkpoint written with {} ({} columns): not resumed, and discarded: {} holds "
        "{} columns of an earlier mismatch and is kept until this run completes",
        policy.path, difference, columns, stale, done_columns(stale));
    return;
  }
  std::filesystem::rename(policy.path, stale);
  logging::log_warning(
      "{}: checkpoint written with {} ({} columns): not resumed, starting afresh. It is kept as "
      "{} until this run completes: to resume it instead, stop this run, rename it back and run "
      "the code version and config that wrote it",
      policy.path, difference, columns, stale);
}

}  // namespace

std::size_t restore_checkpoint(const CheckpointPolicy& policy, ColumnSet& set) {
  if (policy.path.empty() || !std::filesystem::exists(policy.path)) return 0;
  const std::string expected = policy.identity_string();  // a malformed policy is a bug: throws
  try {
    std::string stored;
    {
      const auto file = io::Hdf5File::open_read_only(policy.path);
      stored = file.string_attribute("/", "identity");
    }
    if (stored != expected) {
      keep_aside(policy, identity_difference(stored, policy));
      return 0;
    }
    const auto file = io::Hdf5File::open_read_only(policy.path);
    const auto directions = file.read<std::uint64_t>("/directions");
    const auto done = file.read<std::uint8_t>("/done");
    const auto columns = file.read<float>("/columns");
    if (directions.data != set.directions || columns.data.size() != set.columns.size()) {
      logging::log_warning("{}: checkpoint of another direction set; starting afresh", policy.path);
      return 0;
    }
    // Resuming damaged columns would carry them into F (and F's data hash): verify first.
    const std::string recorded =
        file.has_attribute("/", "data_sha256") ? file.string_attribute("/", "data_sha256") : "";
    if (recorded != checkpoint_data_sha256(directions.data, done.data, columns.data)) {
      logging::log_warning(
          "{}: damaged checkpoint ({}); discarded, all its columns are computed again", policy.path,
          recorded.empty() ? "no data hash" : "its data do not match their hash");
      return 0;
    }
    set.done = done.data;
    set.columns = columns.data;
    return set.done_count();
  } catch (const std::exception& error) {
    logging::log_warning("{}: unreadable checkpoint ({}); starting afresh", policy.path,
                         error.what());
    return 0;
  }
}

void write_checkpoint(const CheckpointPolicy& policy, const ColumnSet& set) {
  if (policy.path.empty()) return;
  io::AtomicFile atomic(policy.path);
  {
    auto file = io::Hdf5File::create(atomic.temporary_path().string());
    file.set_attribute("/", "identity", policy.identity_string());
    file.set_attribute("/", "data_sha256",
                       checkpoint_data_sha256(set.directions, set.done, set.columns));
    file.write("/directions", set.directions, {set.directions.size()});
    file.write("/done", set.done, {set.done.size()});
    file.write("/columns", set.columns, {set.directions.size(), set.cells});
    file.close();
  }
  atomic.commit();
  hold_point("LWIR_HOLD_AFTER_CHECKPOINT");  // the kill -9 tests stop here
}

void compute_columns(const KirchhoffSimulator& simulator, const CameraGeometry& geometry,
                     bool solid_angle_falloff, const CheckpointPolicy& policy, ColumnSet& set,
                     const std::function<void(std::size_t)>& on_column) {
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < set.directions.size(); ++k)
    if (!set.done[k]) todo.push_back(k);
  logging::ProgressReporter progress("directions", set.directions.size(), "directions",
                                     set.done_count());
  std::mutex commit_mutex;
  auto last_checkpoint = std::chrono::steady_clock::now();
  std::exception_ptr failure;
#pragma omp parallel
  {
    auto workspace = simulator.make_workspace();
    std::vector<float> column(set.cells);
#pragma omp for schedule(dynamic, 1)
    for (std::size_t t = 0; t < todo.size(); ++t) {
      if (failure) continue;
      try {
        const std::size_t k = todo[t];
        const auto tangents = direction_tangents(geometry, set.directions[k]);
        simulator.column(tangents[0], tangents[1], solid_angle_falloff, column.data(), *workspace);
        std::lock_guard lock(commit_mutex);
        std::copy(column.begin(), column.end(),
                  set.columns.begin() + std::ptrdiff_t(k * set.cells));
        set.done[k] = 1;
        if (on_column) on_column(k);
        progress.advance();
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last_checkpoint).count() >= policy.interval_s) {
          write_checkpoint(policy, set);
          last_checkpoint = now;
        }
      } catch (...) {
        std::lock_guard lock(commit_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  }
  if (failure) std::rethrow_exception(failure);
  progress.finish();
}

void add_shard_columns(const io::InputArtifact& shard, ColumnSet& set) {
  const auto part = shard.read<float>("/F", {set.cells, 0});
  const auto directions = shard.read<std::uint64_t>("/direction_index", {0}).data;
  if (part.shape[1] != directions.size())
    throw RuntimeError(shard.record().path + ": /F and /direction_index disagree");
  for (std::size_t k = 0; k < directions.size(); ++k) {
    const auto d = directions[k];
    if (d >= set.done.size()) throw RuntimeError(shard.record().path + ": direction out of range");
    for (std::size_t p = 0; p < set.cells; ++p)
      set.columns[d * set.cells + p] = part.data[p * directions.size() + k];
    set.done[d] = 1;
  }
}

void write_imaging_matrix(const std::string& path, const ColumnSet& set,
                          const ImagingMatrixMetadata& metadata, io::Provenance provenance) {
  const CameraGeometry& geometry = *metadata.geometry;
  const SimulationPlan& plan = *metadata.plan;
  const std::size_t cells = set.cells, count = set.directions.size();
  // Transpose to [sensor cell][direction]: F y = x ... y = F x with x over directions.
  std::vector<float> matrix(cells * count);
  for (std::size_t k = 0; k < count; ++k)
    for (std::size_t p = 0; p < cells; ++p) matrix[p * count + k] = set.columns[k * cells + p];
  std::vector<double> tangents, unit;
  for (auto direction : set.directions) {
    const auto t = direction_tangents(geometry, direction);
    const double norm = std::sqrt(1 + t[0] * t[0] + t[1] * t[1]);
    tangents.insert(tangents.end(), {t[0], t[1]});
    unit.insert(unit.end(), {t[0] / norm, t[1] / norm, 1 / norm});
  }
  io::ArtifactWriter writer(path, std::move(provenance));
  writer.write("/F", matrix, {cells, count}, io::DatasetOptions{{128, 128}, 0});
  writer.write("/direction_index", set.directions, {count});
  writer.write("/direction_tangents", tangents, {count, 2});
  writer.write("/directions", unit, {count, 3});
  writer.write("/wavelengths_um", plan.wavelengths_um, {plan.wavelengths_um.size()});
  writer.write("/weights", plan.weights, {plan.weights.size()});
  std::vector<std::int32_t> samples(plan.samples_per_pixel.begin(), plan.samples_per_pixel.end());
  writer.write("/samples_per_pixel", samples, {samples.size()});
  FileAttributes attributes;
  attributes.cells_x = geometry.width_cells();
  attributes.cells_y = geometry.height_cells();
  attributes.cell_pitch_um = geometry.cell_pitch_um();
  attributes.mask_distance_um = geometry.config().mask_distance_um;
  attributes.gap_change_um = metadata.gap_change_um;
  attributes.mask_roll_deg = metadata.mask_roll_deg;
  attributes.mask_offset_x_um = plan.mask_offset_x_um;
  attributes.mask_offset_y_um = plan.mask_offset_y_um;
  attributes.period_x_um = plan.period_x_um;
  attributes.period_y_um = plan.period_y_um;
  attributes.band_limit_deg = std::asin(plan.band_sin) * 180 / std::numbers::pi;
  attributes.taper_start_deg = std::asin(plan.taper_start_sin) * 180 / std::numbers::pi;
  attributes.solid_angle_falloff = metadata.solid_angle_falloff ? 1 : 0;
  attributes.shard_index = metadata.shard_index;
  attributes.shard_count = metadata.shard_count;
  attributes.fft_wisdom_sha256 = metadata.fft_wisdom_sha256;
  io::write_attributes(writer.file(), kFileAttributes, attributes);
  writer.commit();
}

ImagingMatrix read_imaging_matrix(const io::InputArtifact& f_input) {
  ImagingMatrix matrix;
  matrix.width = int(f_input.file().int_attribute("/", "cells_x"));
  matrix.height = int(f_input.file().int_attribute("/", "cells_y"));
  const std::uint64_t n = matrix.size();
  matrix.f = f_input.read<float>("/F", {n, n}).data;
  matrix.direction_tangents = f_input.read<double>("/direction_tangents", {n, 2}).data;
  return matrix;
}

ImagingMatrixSummary read_imaging_matrix_summary(const io::InputArtifact& f_input) {
  FileAttributes attributes;
  io::read_attributes(f_input.file(), kFileAttributes, attributes);
  return {attributes.cells_x,          attributes.cells_y,          attributes.band_limit_deg,
          attributes.mask_offset_x_um, attributes.mask_offset_y_um, attributes.gap_change_um,
          attributes.mask_roll_deg};
}

}  // namespace lwir::optics

namespace lwir::optics {

CameraRadiometry read_imaging_matrix_radiometry(const io::InputArtifact& f_input,
                                                const std::string& why) {
  const auto& file = f_input.file();
  if (!file.has_attribute("/", "config_slice"))
    throw RuntimeError(
        fmt::format("{}: records no config slice: its camera's radiometry ({}) is "
                    "unknown",
                    f_input.record().path, why));
  return camera_radiometry_from_slice(file.string_attribute("/", "config_slice"),
                                      f_input.record().path);
}

std::vector<float> columns_of(const std::vector<float>& f, std::size_t n,
                              const std::vector<std::uint64_t>& directions) {
  std::vector<float> columns(directions.size() * n);
  for (std::size_t k = 0; k < directions.size(); ++k)
    for (std::size_t p = 0; p < n; ++p) columns[k * n + p] = f[p * n + directions[k]];
  return columns;
}

nlohmann::json read_imaging_matrix_spectrum_slice(const io::InputArtifact& f_input,
                                                  const std::string& why) {
  read_imaging_matrix_radiometry(f_input, why);  // the slice is JSON with a valid spectrum
  return nlohmann::json::parse(f_input.file().string_attribute("/", "config_slice"))["spectrum"];
}

}  // namespace lwir::optics
