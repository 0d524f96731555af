#include "common/io/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>

#include "common/core/errors.h"

namespace lwir::io {
namespace {

// Fixed-size registry readable from a signal handler without locks or allocation.
constexpr std::size_t kMaxTemporaries = 64;
constexpr std::size_t kMaxPath = 4096;
struct Slot {
  std::atomic<bool> used{false};
  char path[kMaxPath];
};
std::array<Slot, kMaxTemporaries> g_slots;
std::mutex g_registry_mutex;

int register_temporary(const std::string& path) {
  std::lock_guard lock(g_registry_mutex);
  if (path.size() + 1 > kMaxPath) return -1;
  for (std::size_t i = 0; i < kMaxTemporaries; ++i) {
    if (!g_slots[i].used.load()) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].used.store(true);
      return static_cast<int>(i);
    }
  }
  return -1;
}

void unregister_temporary(int slot) {
  if (slot < 0) return;
  std::lock_guard lock(g_registry_mutex);
  g_slots[static_cast<std::size_t>(slot)].used.store(false);
}

bool process_alive(long pid) {
  return pid > 0 && (kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

// Removes ".<name>.tmp-<pid><ext>" siblings whose writer process no longer exists.
void remove_stale_temporaries(const std::filesystem::path& final_path) {
  const std::string prefix = "." + final_path.filename().string() + ".tmp-";
  std::error_code error;
  const auto directory = final_path.parent_path().empty() ? "." : final_path.parent_path();
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (!process_alive(pid)) std::filesystem::remove(entry.path(), error);
  }
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path final_path) : final_path_(std::move(final_path)) {
  std::error_code error;
  if (!final_path_.parent_path().empty()) {
    std::filesystem::create_directories(final_path_.parent_path(), error);
    if (error)
      throw RuntimeError(final_path_.parent_path().string() +
                         ": cannot create directory: " + error.message());
  }
  remove_stale_temporaries(final_path_);
  temporary_path_ = final_path_.parent_path() /
                    ("." + final_path_.filename().string() + ".tmp-" + std::to_string(getpid()) +
                     final_path_.extension().string());
  slot_ = register_temporary(temporary_path_.string());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code error;
    std::filesystem::remove(temporary_path_, error);
  }
  unregister_temporary(slot_);
}

void AtomicFile::commit() {
  if (committed_) return;
  const int fd = ::open(temporary_path_.c_str(), O_RDONLY);
  if (fd < 0) throw RuntimeError(temporary_path_.string() + ": output was not written");
  ::fsync(fd);
  ::close(fd);
  std::error_code error;
  std::filesystem::rename(temporary_path_, final_path_, error);
  if (error)
    throw RuntimeError(final_path_.string() + ": cannot move output into place: " + error.message());
  committed_ = true;
}

void remove_registered_temporaries_signal_safe() {
  for (auto& slot : g_slots)
    if (slot.used.load()) ::unlink(slot.path);
}

}  // namespace lwir::io
