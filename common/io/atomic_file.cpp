#include "common/io/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <mutex>
#include <stdexcept>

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

// ".<name>.tmp-", built without operator+ on a temporary (GCC 12 warns falsely there).
std::string temporary_prefix(const std::filesystem::path& final_path) {
  std::string prefix(1, '.');
  prefix.append(final_path.filename().string());
  prefix.append(".tmp-");
  return prefix;
}

// Removes ".<name>.tmp-<pid><ext>" siblings whose writer process no longer exists, and the
// temporaries of temporaries ("..<name>.tmp-<pid>..."): a writer that itself writes atomically
// into a side output's temporary (StageContext::side_output).
void remove_stale_temporaries(const std::filesystem::path& final_path) {
  const std::string prefix = temporary_prefix(final_path);
  std::error_code error;
  const auto directory = final_path.parent_path().empty() ? "." : final_path.parent_path();
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    const std::string name = entry.path().filename().string();
    const std::size_t start = name.rfind(prefix, 0) == 0         ? prefix.size()
                              : name.rfind("." + prefix, 0) == 0 ? prefix.size() + 1
                                                                 : 0;
    if (start == 0) continue;
    const long pid = std::strtol(name.c_str() + start, nullptr, 10);
    if (!process_alive(pid)) std::filesystem::remove(entry.path(), error);
  }
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path final_path, Durability durability)
    : final_path_(std::move(final_path)), durability_(durability) {
  std::error_code error;
  if (!final_path_.parent_path().empty()) {
    std::filesystem::create_directories(final_path_.parent_path(), error);
    if (error)
      throw RuntimeError(final_path_.parent_path().string() +
                         ": cannot create directory: " + error.message());
  }
  remove_stale_temporaries(final_path_);
  // The pid (for removing a dead writer's files) and a number of this process's own, so that two
  // threads writing one file (the same cache entry, say) never share a temporary.
  static std::atomic<unsigned long> serial{0};
  std::string name = temporary_prefix(final_path_);
  name.append(std::to_string(getpid()));
  // Appended piece by piece: GCC 12's -Wstringop-overflow misreads `"-" + std::string` here.
  name.append("-");
  name.append(std::to_string(serial++));
  name.append(final_path_.extension().string());
  temporary_path_ = final_path_.parent_path() / name;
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
  if (durability_ == Durability::fsync) ::fsync(fd);
  ::close(fd);
  std::error_code error;
  std::filesystem::rename(temporary_path_, final_path_, error);
  if (error)
    throw RuntimeError(final_path_.string() +
                       ": cannot move output into place: " + error.message());
  committed_ = true;
}

namespace {
extern "C" void remove_temporaries_and_reraise(int signal_number) {
  // Only async-signal-safe calls here: unlink, signal, raise.
  for (auto& slot : g_slots)
    if (slot.used.load()) ::unlink(slot.path);
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}
}  // namespace

void install_cleanup_signal_handlers() {
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP})
    std::signal(signal_number, remove_temporaries_and_reraise);
}

void write_text_atomically(const std::filesystem::path& path, const std::string& text,
                           Durability durability) {
  AtomicFile atomic(path, durability);
  {
    std::ofstream out(atomic.temporary_path(), std::ios::binary);
    out << text;
    if (!out.flush()) throw RuntimeError("cannot write " + atomic.temporary_path().string());
  }
  atomic.commit();
}

}  // namespace lwir::io
