#pragma once
// Write-to-temporary-then-rename: an output appears under its final name only when complete.
// Temporary names are registered so that SIGINT/SIGTERM (handled by the stage main wrapper)
// removes them; a kill -9 may leave a hidden ".<name>.tmp-<pid>" file, which the next writer of the
// same output removes.
#include <filesystem>
#include <string>

namespace lwir::io {

// fsync: the data reach the disk before the rename (artifacts: survive a power loss).
// rename_only: the rename alone, enough against a killed process (dataset files by the
// hundred thousand, where an fsync each would dominate the run).
enum class Durability { fsync, rename_only };

class AtomicFile {
 public:
  // Creates the parent directory if needed. The temporary keeps the final extension so that
  // extension-driven writers (OpenImageIO) pick the right format.
  explicit AtomicFile(std::filesystem::path final_path, Durability durability = Durability::fsync);
  ~AtomicFile();  // removes the temporary unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& temporary_path() const { return temporary_path_; }
  const std::filesystem::path& final_path() const { return final_path_; }
  // fsyncs the temporary and renames it over the final path.
  void commit();

 private:
  std::filesystem::path final_path_;
  std::filesystem::path temporary_path_;
  Durability durability_;
  bool committed_ = false;
  int slot_ = -1;  // index in the signal-safe registry
};

// Writes a whole text file atomically (annotations, JSON, CSV).
void write_text_atomically(const std::filesystem::path& path, const std::string& text,
                           Durability durability = Durability::fsync);

// Installs SIGINT/SIGTERM/SIGHUP handlers that remove every registered temporary, then let the
// signal take its default course (the process still dies of that signal).
void install_cleanup_signal_handlers();

}  // namespace lwir::io
