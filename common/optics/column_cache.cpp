#include "common/optics/column_cache.h"

#include <fmt/format.h>

#include <bit>

#include "common/core/sha256.h"
#include "common/io/atomic_file.h"
#include "common/io/hdf5_file.h"

namespace lwir::optics {
namespace {

std::string values_sha256(const std::vector<float>& column) {
  return sha256_hex(std::string_view(reinterpret_cast<const char*>(column.data()),
                                     column.size() * sizeof(float)));
}

// The exact bits of both tangents, as hex: a file name and an identity.
std::string tangent_bits(double tangent_x, double tangent_y) {
  return fmt::format("{:016x}_{:016x}", std::bit_cast<std::uint64_t>(tangent_x),
                     std::bit_cast<std::uint64_t>(tangent_y));
}

}  // namespace

ColumnCache::ColumnCache(std::filesystem::path root, std::string camera_key, std::size_t cells)
    : directory_(std::move(root) / sha256_hex(camera_key).substr(0, 16)),
      key_(std::move(camera_key)),
      cells_(cells) {}

std::filesystem::path ColumnCache::entry_path(std::uint64_t direction) const {
  return directory_ / fmt::format("d{:06d}.h5", direction);
}

// Each entry names what it holds ("direction 123", or the tangents' bits), checked on load.
std::optional<std::vector<float>> ColumnCache::load_entry(const std::filesystem::path& path,
                                                          const std::string& id) const {
  if (!std::filesystem::exists(path)) return std::nullopt;
  try {
    const auto file = io::Hdf5File::open_read_only(path.string());
    if (file.string_attribute("/", "camera_key") != key_) return std::nullopt;  // stale
    const bool grid = id.rfind("direction ", 0) == 0;
    const std::string held = grid
                                 ? fmt::format("direction {}", file.int_attribute("/", "direction"))
                                 : file.string_attribute("/", "tangents");
    if (held != id) return std::nullopt;
    auto column = file.read<float>("/column");
    if (column.data.size() != cells_ ||
        values_sha256(column.data) != file.string_attribute("/", "column_sha256"))
      return std::nullopt;  // damaged
    return std::move(column.data);
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable: damaged or foreign
  }
}

void ColumnCache::store_entry(const std::filesystem::path& path, const std::string& id,
                              const std::vector<float>& column) const {
  std::filesystem::create_directories(directory_);
  io::AtomicFile atomic(path, io::Durability::rename_only);
  {
    auto file = io::Hdf5File::create(atomic.temporary_path().string());
    file.set_attribute("/", "camera_key", key_);
    if (id.rfind("direction ", 0) == 0)
      file.set_attribute("/", "direction", std::int64_t(std::stoull(id.substr(10))));
    else
      file.set_attribute("/", "tangents", id);
    file.set_attribute("/", "column_sha256", values_sha256(column));
    file.write("/column", column, {column.size()});
    file.close();
  }
  atomic.commit();
}

std::optional<std::vector<float>> ColumnCache::load(std::uint64_t direction) const {
  return load_entry(entry_path(direction), fmt::format("direction {}", direction));
}

void ColumnCache::store(std::uint64_t direction, const std::vector<float>& column) const {
  store_entry(entry_path(direction), fmt::format("direction {}", direction), column);
}

std::filesystem::path ColumnCache::entry_path(double tangent_x, double tangent_y) const {
  return directory_ / fmt::format("t{}.h5", tangent_bits(tangent_x, tangent_y));
}

std::optional<std::vector<float>> ColumnCache::load(double tangent_x, double tangent_y) const {
  return load_entry(entry_path(tangent_x, tangent_y), tangent_bits(tangent_x, tangent_y));
}

void ColumnCache::store(double tangent_x, double tangent_y,
                        const std::vector<float>& column) const {
  store_entry(entry_path(tangent_x, tangent_y), tangent_bits(tangent_x, tangent_y), column);
}

}  // namespace lwir::optics
