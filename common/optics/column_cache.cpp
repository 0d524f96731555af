#include "common/optics/column_cache.h"

#include <fmt/format.h>

#include "common/core/sha256.h"
#include "common/io/atomic_file.h"
#include "common/io/hdf5_file.h"

namespace lwir::optics {
namespace {

std::string values_sha256(const std::vector<float>& column) {
  return sha256_hex(std::string_view(reinterpret_cast<const char*>(column.data()),
                                     column.size() * sizeof(float)));
}

}  // namespace

ColumnCache::ColumnCache(std::filesystem::path root, std::string camera_key, std::size_t cells)
    : directory_(std::move(root) / sha256_hex(camera_key).substr(0, 16)),
      key_(std::move(camera_key)),
      cells_(cells) {}

std::filesystem::path ColumnCache::entry_path(std::uint64_t direction) const {
  return directory_ / fmt::format("d{:06d}.h5", direction);
}

std::optional<std::vector<float>> ColumnCache::load(std::uint64_t direction) const {
  const auto path = entry_path(direction);
  if (!std::filesystem::exists(path)) return std::nullopt;
  try {
    const auto file = io::Hdf5File::open_read_only(path.string());
    if (file.string_attribute("/", "camera_key") != key_ ||
        file.int_attribute("/", "direction") != std::int64_t(direction))
      return std::nullopt;  // stale: another camera, mask, code version or FFT plans
    auto column = file.read<float>("/column");
    if (column.data.size() != cells_ ||
        values_sha256(column.data) != file.string_attribute("/", "column_sha256"))
      return std::nullopt;  // damaged
    return std::move(column.data);
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable: damaged or foreign
  }
}

void ColumnCache::store(std::uint64_t direction, const std::vector<float>& column) const {
  std::filesystem::create_directories(directory_);
  io::AtomicFile atomic(entry_path(direction), io::Durability::rename_only);
  {
    auto file = io::Hdf5File::create(atomic.temporary_path().string());
    file.set_attribute("/", "camera_key", key_);
    file.set_attribute("/", "direction", std::int64_t(direction));
    file.set_attribute("/", "column_sha256", values_sha256(column));
    file.write("/column", column, {column.size()});
    file.close();
  }
  atomic.commit();
}

}  // namespace lwir::optics
