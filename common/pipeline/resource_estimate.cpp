#include "common/pipeline/resource_estimate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "common/core/errors.h"
#include "common/io/run_directory.h"
#include "common/logging/log.h"
#include "common/optics/camera_geometry.h"
#include "common/optics/kirchhoff_simulator.h"
#include "common/optics/mask_design.h"
#include "common/optics/spectrum.h"
#include "common/pipeline/stage_registry.h"
#include "common/ura/ura_config.h"

namespace lwir::pipeline {
namespace {

// The process, its libraries and the buffers too small to count one by one.
constexpr std::uint64_t kAllowanceBytes = 200ull << 20;

// A direction of kirchhoff-sim costs about sum over wavelengths of N log2 N (N: points of that
// wavelength's grid: the angular-spectrum transforms dominate). Calibrated on the paper camera
// (grids 5760 x 5040, 2 x 4608 x 4032, 2 x 3456 x 3024: 2.10e9) at 1.5 directions/s on 2 threads
// of the 2-core development machine (docs/cluster.md): 1.33 thread-seconds per direction.
constexpr double kThreadSecondsPerTransformPoint = 1.333 / 2.104e9;

struct Camera {
  optics::GeometryConfig geometry_config;
  int width = 0, height = 0;
  std::uint64_t cells() const { return std::uint64_t(width) * std::uint64_t(height); }
};

std::optional<Camera> camera_of(config::RunConfig& config) {
  if (!config.has_section("ura") || !config.has_section("geometry")) return std::nullopt;
  auto ura_node = config.section("ura", "the resource estimate");
  auto geometry_node = config.section("geometry", "the resource estimate");
  const auto pattern = ura::parse_ura_config(ura_node);
  return Camera{optics::parse_geometry_config(geometry_node), pattern.width, pattern.height};
}

// The mask raster's pixels: the mosaic's, or a lens's clear aperture (optics/mask_design.cpp,
// design_lens), which can be far larger.
std::uint64_t mask_raster_pixels(config::RunConfig& config, const optics::CameraGeometry& geometry,
                                 bool* lens) {
  *lens = false;
  if (config.has_section("mask")) {
    auto mask_node = config.section("mask", "the resource estimate");
    const auto mask = optics::parse_mask_config(mask_node);
    if (mask.is_lens()) {
      *lens = true;
      const auto side =
          std::uint64_t(std::ceil(mask.lens.clear_aperture_um / geometry.config().raster_pitch_um));
      return side * side;
    }
  }
  return std::uint64_t(geometry.mask_raster_width_px()) *
         std::uint64_t(geometry.mask_raster_height_px());
}

std::string gib(std::uint64_t bytes) {
  return fmt::format("{:.2f} GiB", double(bytes) / double(1ull << 30));
}

}  // namespace

std::optional<StageResources> estimate_stage_resources(const std::string& stage,
                                                       config::RunConfig& config, int threads,
                                                       int shard_count) {
  const auto camera = camera_of(config);
  if (!camera) return std::nullopt;
  const optics::CameraGeometry geometry(camera->geometry_config, camera->width, camera->height);
  const std::uint64_t n = camera->cells();
  threads = std::max(threads, 1);
  StageResources resources{stage, kAllowanceBytes, 0, 0, ""};
  bool lens = false;
  const auto raster_pixels = mask_raster_pixels(config, geometry, &lens);
  if (stage == "fzp-mask") {
    if (lens) {
      // A lens: uint8 transmission and float thickness, and the written copies of both.
      resources.memory_bytes += 10 * raster_pixels;
      resources.disk_bytes = 5 * raster_pixels;
      resources.basis =
          fmt::format("{:.0f} x {:.0f} px lens raster (clear aperture) at {} um",
                      std::sqrt(double(raster_pixels)), std::sqrt(double(raster_pixels)),
                      camera->geometry_config.raster_pitch_um);
      return resources;
    }
    // The raster (uint8 transmission, uint16 owner map) and the written copy of the transmission.
    resources.memory_bytes += 4 * raster_pixels;
    resources.disk_bytes = raster_pixels;  // mask.h5 (compressed: less) and the GDSII
    resources.basis =
        fmt::format("{} x {} um mask raster at {} um", geometry.mask_width_um(),
                    geometry.mask_height_um(), camera->geometry_config.raster_pitch_um);
    return resources;
  }
  if (stage == "kirchhoff-sim") {
    if (!config.has_section("spectrum") || !config.has_section("simulation")) return std::nullopt;
    auto spectrum_node = config.section("spectrum", "the resource estimate");
    auto simulation_node = config.section("simulation", "the resource estimate");
    const auto spectral = optics::spectral_nodes(optics::parse_spectrum_config(spectrum_node));
    const auto simulation = optics::parse_simulation_config(simulation_node);
    const auto plan = optics::plan_simulation(geometry, simulation, spectral);
    const auto footprint = optics::simulator_footprint(geometry, plan);
    // The columns of this process (all of F, or one shard's), and their copy as they are written.
    const std::uint64_t columns = (n + std::uint64_t(shard_count) - 1) / std::uint64_t(shard_count);
    const std::uint64_t f_bytes = n * columns * sizeof(float);
    // The raster as read (a lens's thickness too: 5 bytes a pixel).
    resources.memory_bytes += (lens ? 5 : 1) * raster_pixels + footprint.shared_bytes +
                              std::uint64_t(threads) * footprint.per_thread_bytes + 2 * f_bytes;
    // The output and its checkpoint side by side at the end, and a checkpoint of another
    // identity kept aside until then (optics::restore_checkpoint).
    resources.disk_bytes = 3 * f_bytes;
    double transform_points = 0;
    for (const int samples : plan.samples_per_pixel) {
      const double points = double(plan.period_cells_x) * double(plan.period_cells_y) *
                            std::pow(double(camera->geometry_config.binning) * samples, 2);
      transform_points += points * std::log2(points);
    }
    // Each column lights s x s directions of its cell (simulation.direction_samples).
    const double lit_directions = double(plan.direction_samples) * plan.direction_samples;
    resources.seconds = double(columns) * lit_directions * transform_points *
                        kThreadSecondsPerTransformPoint / double(threads);
    resources.basis =
        fmt::format("{} x {} F{}, simulator {} shared + {} per thread x {} threads", n, columns,
                    shard_count > 1 ? fmt::format(" (shard of {})", shard_count) : "",
                    gib(footprint.shared_bytes), gib(footprint.per_thread_bytes), threads);
    return resources;
  }
  if (stage == "tikhonov") {
    // dgesdd through LAPACKE's row-major interface: A, U and Vt (double), their column-major
    // copies, and dgesdd's workspace (about 3 n^2 for jobz 'S'): 9 n^2 doubles. Measured: 8.8 GiB
    // for n = 11557 (lwir-bench-tikhonov), i.e. 8.85 n^2 doubles.
    resources.memory_bytes += 9 * n * n * sizeof(double);
    resources.disk_bytes = n * n * sizeof(float);  // Fstar.h5
    resources.basis = fmt::format("SVD of the {} x {} F", n, n);
    return resources;
  }
  return std::nullopt;
}

std::vector<std::string> stage_and_downstream(const std::string& stage) {
  std::set<std::string> reached = {stage};
  std::vector<std::string> order = {stage};
  // all_stages() lists upstream first, so one pass in order reaches everything downstream.
  for (const auto& info : all_stages()) {
    if (reached.count(info.name)) continue;
    for (const auto& input : info.inputs)
      if (reached.count(input)) {
        reached.insert(info.name);
        order.push_back(info.name);
        break;
      }
  }
  return order;
}

std::uint64_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string key;
    std::uint64_t kib = 0;
    if (fields >> key >> kib && key == "MemAvailable:") return kib * 1024;
  }
  return 0;
}

void check_resources(const std::string& stage, config::RunConfig& config,
                     const std::string& artifact_dir, int threads, int shard_count, bool self_only,
                     bool force) {
  const std::uint64_t memory = available_memory_bytes();
  const std::uint64_t disk = io::free_disk_bytes(artifact_dir);
  std::uint64_t disk_needed = 0;
  // A lens or pinhole camera (one aperture) is measured from columns of F (lens-mtf); only its
  // own stages are refused, its whole F only when kirchhoff-sim itself runs.
  bool single_aperture = false;
  if (config.has_section("ura")) {
    auto ura_node = config.section("ura", "the resource estimate");
    single_aperture = ura::parse_ura_config(ura_node).single_aperture();
  }
  for (const auto& name :
       self_only ? std::vector<std::string>{stage} : stage_and_downstream(stage)) {
    const auto estimate =
        estimate_stage_resources(name, config, threads, name == stage ? shard_count : 1);
    if (!estimate) continue;
    disk_needed += estimate->disk_bytes;
    if (name == stage)
      logging::log_info("estimated peak memory {} (available {}), disk {} ({} free): {}",
                        gib(estimate->memory_bytes), gib(memory), gib(estimate->disk_bytes),
                        gib(disk), estimate->basis);
    std::string problem;
    if (memory > 0 && estimate->memory_bytes > memory)
      problem = fmt::format("{} needs about {} of memory ({}), this machine has {} available", name,
                            gib(estimate->memory_bytes), estimate->basis, gib(memory));
    else if (disk_needed > disk)
      problem = fmt::format("{} and the stages before it from {} on write about {}, {} has {} free",
                            name, stage, gib(disk_needed), artifact_dir, gib(disk));
    if (problem.empty()) continue;
    if (single_aperture && name != stage) {
      logging::log_warning("{}: {} (a camera of one aperture: lens-mtf needs only columns of F)",
                           config.file_path(), problem);
      continue;
    }
    const auto camera = camera_of(config);
    const std::string message = fmt::format(
        "{}: the camera of {} x {} cells (ura, geometry): {}{}", config.file_path(), camera->width,
        camera->height, problem, force ? " (--force: running anyway)" : "; --force to run anyway");
    if (!force) throw RuntimeError(message);
    logging::log_warning("{}", message);
  }
}

}  // namespace lwir::pipeline
