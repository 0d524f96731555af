#include "common/io/staged_directory.h"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <string>

#include "common/core/errors.h"

namespace lwir::io {
namespace {

// Removes <parent>/.<name>.tmp-<pid> and .<name>.old-<pid> folders whose process is gone.
void remove_abandoned(const std::filesystem::path& final_path) {
  const auto parent =
      final_path.parent_path().empty() ? std::filesystem::path(".") : final_path.parent_path();
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(parent, error)) {
    const std::string name = entry.path().filename().string();
    for (const char* kind : {".tmp-", ".old-"}) {
      const std::string prefix = fmt::format(".{}{}", final_path.filename().string(), kind);
      if (name.rfind(prefix, 0) != 0) continue;
      const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
      if (pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH)
        std::filesystem::remove_all(entry.path(), error);
    }
  }
}

}  // namespace

StagedDirectory::StagedDirectory(std::filesystem::path final_path) : final_(std::move(final_path)) {
  std::filesystem::create_directories(final_.parent_path().empty() ? "." : final_.parent_path());
  remove_abandoned(final_);
  staging_ = final_.parent_path() / fmt::format(".{}.tmp-{}", final_.filename().string(), getpid());
  std::filesystem::remove_all(staging_);
  std::error_code error;
  std::filesystem::create_directories(staging_, error);
  if (error)
    throw RuntimeError(
        fmt::format("{}: cannot create the output folder: {}", staging_.string(), error.message()));
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code error;
  std::filesystem::remove_all(staging_, error);
}

void StagedDirectory::commit() {
  const auto aside =
      final_.parent_path() / fmt::format(".{}.old-{}", final_.filename().string(), getpid());
  std::error_code error;
  if (std::filesystem::exists(final_)) {
    std::filesystem::rename(final_, aside, error);
    if (error)
      throw RuntimeError(fmt::format("{}: cannot move the previous outputs aside: {}",
                                     final_.string(), error.message()));
  }
  std::filesystem::rename(staging_, final_, error);
  if (error)
    throw RuntimeError(fmt::format("{}: cannot put the new outputs in place: {}", final_.string(),
                                   error.message()));
  committed_ = true;
  std::filesystem::remove_all(aside, error);
}

}  // namespace lwir::io
