#pragma once
// A cache of F's columns beside a run (artifacts/<run>/column_cache/), for studies that need only
// some columns of a camera: one HDF5 file per (camera, direction) holding the column, the camera
// key it was made for and the SHA-256 of its values. An entry of another key (stale) or whose
// values no longer match their hash (damaged) is not used, and is replaced when recomputed.
// Disk: 4 bytes per sensor cell plus a few KiB per entry (paper camera: 51 KiB a column, measured;
// about 0.6 GB for all 11,557; docs/simulation.md).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lwir::optics {

class ColumnCache {
 public:
  // `root`: the run's column_cache/ folder; `camera_key`: everything the columns depend on.
  ColumnCache(std::filesystem::path root, std::string camera_key, std::size_t cells);

  std::optional<std::vector<float>> load(std::uint64_t direction) const;
  void store(std::uint64_t direction, const std::vector<float>& column) const;
  std::filesystem::path entry_path(std::uint64_t direction) const;
  // The same for a direction off the grid, given by its tangents (calibrate's point sources):
  // named by the tangents' bits, which the entry holds and load checks.
  std::optional<std::vector<float>> load(double tangent_x, double tangent_y) const;
  void store(double tangent_x, double tangent_y, const std::vector<float>& column) const;
  std::filesystem::path entry_path(double tangent_x, double tangent_y) const;
  const std::filesystem::path& directory() const { return directory_; }

 private:
  std::optional<std::vector<float>> load_entry(const std::filesystem::path& path,
                                               const std::string& id) const;
  void store_entry(const std::filesystem::path& path, const std::string& id,
                   const std::vector<float>& column) const;

  std::filesystem::path directory_;
  std::string key_;
  std::size_t cells_;
};

}  // namespace lwir::optics
