#pragma once
// The run's artifact directory as a stage uses it: created and proven writable before any work
// (a probe file; free space against what the stage will write), and locked, so that two stages
// or two makes never write one run at once (docs/pipeline.md, "Guarantees").
#include <cstdint>
#include <filesystem>
#include <string>

namespace lwir::io {

// Creates `directory` if needed and writes, syncs and removes a probe file in it. Throws a
// RuntimeError naming the directory and the system error (missing parent, read-only, full).
void ensure_writable_directory(const std::filesystem::path& directory);

// The identity of an artifact as its writer left it: "SIZE SECONDS.NANOSECONDS" of its size and
// modification time, the format of `stat -c '%s %.9Y'` (Makefile.pipeline and `make status`
// compare it), or "" when the file does not exist.
std::string artifact_identity(const std::filesystem::path& artifact);
// After a stage has written its main artifact: <directory>/.stamps/<stage>.artifact holds its
// identity, so that a hand-edited, damaged or replaced artifact makes the stage stale
// (pipelines/stage_rule.mk).
void record_artifact_identity(const std::filesystem::path& directory, const std::string& stage,
                              const std::filesystem::path& artifact);

// Free bytes for an unprivileged writer on the file system holding `directory`.
std::uint64_t free_disk_bytes(const std::filesystem::path& directory);

// flock(2) on <directory>/.lock for the life of the object. A stage holds it exclusively; the
// shards of one stage (`--shard`, `--directions`) share it, so they run side by side but never
// beside a whole-run stage. When it is taken, a message names the holder and the call waits,
// or with `wait` false throws a RuntimeError. A make recipe that already holds the lock (the
// environment variable LWIR_RUN_LOCK_HELD names its lock file) passes it on: no second lock.
class RunDirectoryLock {
 public:
  enum class Mode { exclusive, shared };
  RunDirectoryLock(const std::filesystem::path& directory, Mode mode, bool wait,
                   const std::string& holder);
  ~RunDirectoryLock();
  RunDirectoryLock(const RunDirectoryLock&) = delete;
  RunDirectoryLock& operator=(const RunDirectoryLock&) = delete;
  // Whether this process holds it itself (false: inherited from make).
  bool held_here() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace lwir::io
