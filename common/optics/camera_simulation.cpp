#include "common/optics/camera_simulation.h"

#include <fmt/format.h>

#include <map>

#include "common/core/code_version.h"
#include "common/core/errors.h"
#include "common/core/sha256.h"
#include "common/fft/fft_wisdom.h"
#include "common/logging/log.h"
#include "common/optics/column_cache.h"
#include "common/optics/mask_roll.h"

namespace lwir::optics {
namespace {

GeometryConfig assembled_config(const CameraDescription& camera) {
  auto config = camera.geometry;
  config.mask_distance_um = assembled_gap_um(camera.geometry, camera.simulation.assembly);
  return config;
}

}  // namespace

CameraDescription describe_camera(config::RunConfig& run, const io::InputArtifact& mask,
                                  const std::string& needed_by) {
  CameraDescription camera;
  auto geometry = run.section("geometry", needed_by);
  auto spectrum = run.section("spectrum", needed_by);
  auto simulation = run.section("simulation", needed_by);
  camera.geometry = parse_geometry_config(geometry);
  camera.spectrum = parse_spectrum_config(spectrum);
  camera.simulation = parse_simulation_config(simulation);
  camera.cells_x = int(mask.file().int_attribute("/", "cells_x"));
  camera.cells_y = int(mask.file().int_attribute("/", "cells_y"));
  camera.geometry_spectrum_slice = run.canonical_slice({"geometry", "spectrum"});
  camera.mask_data_sha256 = mask.record().data_sha256;
  return camera;
}

std::string simulation_identity(const SimulationConfig& s) {
  return fmt::format(
             "band_limit_deg {:.17g} band_taper_deg {:.17g} max_sample_pitch_wavelengths {:.17g} "
             "solid_angle_falloff {} mask_offset_x_um {:.17g} mask_offset_y_um {:.17g} "
             "gap_change_um "
             "{:.17g} mask_roll_deg {:.17g}",
             s.band_limit_deg, s.band_taper_deg, s.max_sample_pitch_wavelengths,
             s.solid_angle_falloff, s.assembly.offset_x_um, s.assembly.offset_y_um,
             s.assembly.gap_change_um, s.assembly.roll_deg) +
         // Named only when not the default, so that the keys of earlier caches stay valid.
         (s.mask_roll_resampling == RollResampling::nearest
              ? std::string()
              : std::string(" mask_roll_resampling ") +
                    roll_resampling_name(s.mask_roll_resampling)) +
         (s.direction_samples == 1 ? std::string()
                                   : fmt::format(" direction_samples {}", s.direction_samples));
}

CameraSimulation::CameraSimulation(CameraDescription camera, const MaskRaster& raster,
                                   std::filesystem::path run_dir, fft::Planning planning)
    : camera_(std::move(camera)),
      run_dir_(std::move(run_dir)),
      nominal_(camera_.geometry, camera_.cells_x, camera_.cells_y),
      assembled_(assembled_config(camera_), camera_.cells_x, camera_.cells_y),
      plan_(plan_simulation(nominal_, camera_.simulation, spectral_nodes(camera_.spectrum))),
      raster_(roll_mask(raster, camera_.simulation.assembly.roll_deg,
                        camera_.simulation.mask_roll_resampling)),
      planning_(planning) {
  if (planning_ == fft::Planning::estimate) wisdom_sha256_ = "estimate";
}

CameraSimulation::~CameraSimulation() = default;

std::string CameraSimulation::wisdom_key() const {
  // The FFT sizes follow from the camera and the assembled gap, not from the mask.
  return fmt::format("{} {}x{} {}", camera_.geometry_spectrum_slice, camera_.cells_x,
                     camera_.cells_y, simulation_identity(camera_.simulation));
}

std::filesystem::path CameraSimulation::wisdom_path() const {
  return run_dir_ / "fftw_wisdom" / (sha256_hex(wisdom_key()).substr(0, 16) + ".wisdom");
}

const std::string& CameraSimulation::wisdom_sha256() {
  if (wisdom_sha256_.empty()) {
    const auto path = wisdom_path();
    if (fft::is_wisdom_for(path, wisdom_key()))
      wisdom_sha256_ = sha256_file_hex(path.string());  // renamed into place when complete
    else
      simulator();  // measures the plans and saves them (replacing a foreign or damaged file)
  }
  return wisdom_sha256_;
}

std::string CameraSimulation::key() {
  return fmt::format("{} {}x{} {} mask {} code {} wisdom {}", camera_.geometry_spectrum_slice,
                     camera_.cells_x, camera_.cells_y, simulation_identity(camera_.simulation),
                     camera_.mask_data_sha256, code_version(), wisdom_sha256());
}

const KirchhoffSimulator& CameraSimulation::simulator() {
  if (!simulator_ && planning_ == fft::Planning::estimate) {
    simulator_ = std::make_unique<KirchhoffSimulator>(
        assembled_, raster_, plan_, FieldWeighting::flux, fft::Planning::estimate);
  } else if (!simulator_) {
    const auto path = wisdom_path();
    std::filesystem::create_directories(path.parent_path());
    fft::WisdomFile wisdom(path, wisdom_key());  // waits for a process measuring this camera
    simulator_ = std::make_unique<KirchhoffSimulator>(assembled_, raster_, plan_);
    wisdom_sha256_ = wisdom.save();
  }
  return *simulator_;
}

void CameraSimulation::compute(ColumnSet& set, const CheckpointPolicy& policy,
                               const std::function<void(std::size_t)>& on_column) {
  compute_columns(simulator(), nominal_, camera_.simulation.solid_angle_falloff, policy, set,
                  on_column);
}

ColumnSet CameraSimulation::cached_columns(const std::vector<std::uint64_t>& directions,
                                           ColumnCounts* counts) {
  const std::size_t n = cells();
  for (auto direction : directions)
    if (direction >= n)
      throw InternalError(fmt::format("direction {} outside the {}x{} grid", direction,
                                      camera_.cells_x, camera_.cells_y));
  const ColumnCache cache(run_dir_ / "column_cache", key(), n);
  ColumnSet set;
  set.cells = n;
  set.directions = directions;
  set.columns.assign(directions.size() * n, 0.0f);
  set.done.assign(directions.size(), 0);
  std::size_t reused = 0;
  // A direction asked for twice is computed once (marked done here, copied afterwards).
  std::map<std::uint64_t, std::size_t> first_of;
  std::vector<std::pair<std::size_t, std::size_t>> repeats;
  for (std::size_t k = 0; k < directions.size(); ++k) {
    if (const auto [at, inserted] = first_of.try_emplace(directions[k], k); !inserted) {
      repeats.emplace_back(k, at->second);
      set.done[k] = 1;
      ++reused;
    } else if (auto column = cache.load(directions[k])) {
      std::copy(column->begin(), column->end(), set.columns.begin() + std::ptrdiff_t(k * n));
      set.done[k] = 1;
      ++reused;
    }
  }
  if (reused < directions.size())
    compute(set, {}, [&](std::size_t k) {
      cache.store(directions[k],
                  std::vector<float>(set.columns.begin() + std::ptrdiff_t(k * n),
                                     set.columns.begin() + std::ptrdiff_t((k + 1) * n)));
    });
  for (const auto& [k, first] : repeats)
    std::copy(set.columns.begin() + std::ptrdiff_t(first * n),
              set.columns.begin() + std::ptrdiff_t((first + 1) * n),
              set.columns.begin() + std::ptrdiff_t(k * n));
  if (counts) {
    counts->reused += reused;
    counts->simulated += directions.size() - reused;
  }
  return set;
}

std::vector<float> CameraSimulation::columns_at(const std::vector<std::array<double, 2>>& tangents,
                                                ColumnCounts* counts) {
  const std::size_t n = cells();
  const ColumnCache cache(run_dir_ / "column_cache", key(), n);
  std::vector<float> columns(tangents.size() * n, 0.0f);
  std::vector<std::size_t> todo;
  // A direction asked for twice is computed once (two threads would write one cache entry).
  std::map<std::array<double, 2>, std::size_t> first_of;
  std::vector<std::pair<std::size_t, std::size_t>> repeats;  // (k, the first k of its tangents)
  for (std::size_t k = 0; k < tangents.size(); ++k) {
    const auto [at, inserted] = first_of.try_emplace(tangents[k], k);
    if (!inserted) {
      repeats.emplace_back(k, at->second);
      continue;
    }
    if (auto column = cache.load(tangents[k][0], tangents[k][1]))
      std::copy(column->begin(), column->end(), columns.begin() + std::ptrdiff_t(k * n));
    else
      todo.push_back(k);
  }
  if (!todo.empty()) {
    const auto& simulator = this->simulator();
    std::exception_ptr failure;
#pragma omp parallel
    {
      auto workspace = simulator.make_workspace();
      std::vector<float> column(n);
#pragma omp for schedule(dynamic, 1)
      for (std::size_t t = 0; t < todo.size(); ++t) {
        if (failure) continue;
        try {
          const std::size_t k = todo[t];
          simulator.column(tangents[k][0], tangents[k][1], camera_.simulation.solid_angle_falloff,
                           column.data(), *workspace);
          std::copy(column.begin(), column.end(), columns.begin() + std::ptrdiff_t(k * n));
          cache.store(tangents[k][0], tangents[k][1], column);
        } catch (...) {
#pragma omp critical
          if (!failure) failure = std::current_exception();
        }
      }
    }
    if (failure) std::rethrow_exception(failure);
  }
  for (const auto& [k, first] : repeats)
    std::copy(columns.begin() + std::ptrdiff_t(first * n),
              columns.begin() + std::ptrdiff_t((first + 1) * n),
              columns.begin() + std::ptrdiff_t(k * n));
  if (counts) {
    counts->reused += tangents.size() - todo.size();
    counts->simulated += todo.size();
  }
  return columns;
}

std::size_t CameraSimulation::cached_count(const std::vector<std::uint64_t>& directions) {
  const ColumnCache cache(run_dir_ / "column_cache", key(), cells());
  std::size_t held = 0;
  for (auto direction : directions)
    if (cache.load(direction)) ++held;
  return held;
}

}  // namespace lwir::optics
