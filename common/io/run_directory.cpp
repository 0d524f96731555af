#include "common/io/run_directory.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "common/core/errors.h"
#include "common/io/atomic_file.h"
#include "common/logging/log.h"

namespace lwir::io {
namespace {

std::string system_error_text() {
  return std::strerror(errno);
}

// What the holder wrote into the lock file ("lwir-tikhonov pid 1234"), for the wait message.
std::string lock_holder(const std::filesystem::path& lock_path) {
  std::ifstream in(lock_path);
  std::string line;
  std::getline(in, line);
  return line.empty() ? "another stage or make" : line;
}

}  // namespace

void ensure_writable_directory(const std::filesystem::path& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error)
    throw RuntimeError(fmt::format("{}: cannot create the run directory: {}", directory.string(),
                                   error.message()));
  // Probes of killed stages (kill -9 between write and unlink).
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    const std::string name = entry.path().filename().string();
    const std::string prefix = ".write-probe-";
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH)
      std::filesystem::remove(entry.path(), error);
  }
  const auto probe = directory / fmt::format(".write-probe-{}", getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0)
    throw RuntimeError(
        fmt::format("{}: not writable: {}", directory.string(), system_error_text()));
  const char byte[4096] = {};
  const bool written = ::write(fd, byte, sizeof(byte)) == ssize_t(sizeof(byte)) && ::fsync(fd) == 0;
  const std::string failure = written ? "" : system_error_text();
  ::close(fd);
  ::unlink(probe.c_str());
  if (!written)
    throw RuntimeError(fmt::format("{}: cannot write: {}", directory.string(), failure));
}

std::string artifact_identity(const std::filesystem::path& artifact) {
  struct stat status {};
  if (::stat(artifact.c_str(), &status) != 0) return "";
  return fmt::format("{} {}.{:09d}", status.st_size, status.st_mtim.tv_sec, status.st_mtim.tv_nsec);
}

void record_artifact_identity(const std::filesystem::path& directory, const std::string& stage,
                              const std::filesystem::path& artifact) {
  const auto stamps = directory / ".stamps";
  std::filesystem::create_directories(stamps);
  write_text_atomically(stamps / (stage + ".artifact"), artifact_identity(artifact) + "\n");
}

std::uint64_t free_disk_bytes(const std::filesystem::path& directory) {
  struct statvfs status {};
  if (::statvfs(directory.c_str(), &status) != 0)
    throw RuntimeError(
        fmt::format("{}: cannot read the free space: {}", directory.string(), system_error_text()));
  return std::uint64_t(status.f_bavail) * status.f_frsize;
}

RunDirectoryLock::RunDirectoryLock(const std::filesystem::path& directory, Mode mode, bool wait,
                                   const std::string& holder) {
  const auto lock_path = directory / ".lock";
  std::error_code ignored;
  const auto canonical = std::filesystem::weakly_canonical(lock_path, ignored);
  if (const char* held = std::getenv("LWIR_RUN_LOCK_HELD"); held && *held) {
    if (std::filesystem::weakly_canonical(held, ignored) == canonical) return;
  }
  fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw RuntimeError(
        fmt::format("{}: cannot open the run lock: {}", lock_path.string(), system_error_text()));
  const int operation = mode == Mode::exclusive ? LOCK_EX : LOCK_SH;
  if (::flock(fd_, operation | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK) {
      const std::string failure = system_error_text();
      ::close(fd_);
      fd_ = -1;
      throw RuntimeError(fmt::format("{}: cannot lock: {}", lock_path.string(), failure));
    }
    const std::string message =
        fmt::format("{} is locked by {}", directory.string(), lock_holder(lock_path));
    if (!wait) {
      ::close(fd_);
      fd_ = -1;
      throw RuntimeError(message + " (--no-wait: not waiting)");
    }
    logging::log_info("{}; waiting for it to finish", message);
    while (::flock(fd_, operation) != 0) {
      if (errno == EINTR) continue;
      const std::string failure = system_error_text();
      ::close(fd_);
      fd_ = -1;
      throw RuntimeError(fmt::format("{}: cannot lock: {}", lock_path.string(), failure));
    }
  }
  if (mode == Mode::exclusive) {
    // Who holds it, for the message of the next one that waits.
    const std::string text = holder + "\n";
    if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, text.data(), text.size(), 0);
  }
}

RunDirectoryLock::~RunDirectoryLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace lwir::io
