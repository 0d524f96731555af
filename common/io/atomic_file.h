#pragma once
// Write-to-temporary-then-rename: an output appears under its final name only when complete.
// Temporary names are registered so that SIGINT/SIGTERM (handled by the stage main wrapper)
// removes them; a kill -9 may leave a hidden ".<name>.tmp-<pid>" file, which the next writer of the
// same output removes.
#include <filesystem>
#include <string>

namespace lwir::io {

class AtomicFile {
 public:
  // Creates the parent directory if needed. The temporary keeps the final extension so that
  // extension-driven writers (OpenImageIO) pick the right format.
  explicit AtomicFile(std::filesystem::path final_path);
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
  bool committed_ = false;
  int slot_ = -1;  // index in the signal-safe registry
};

// Installs SIGINT/SIGTERM/SIGHUP handlers that remove every registered temporary, then let the
// signal take its default course (the process still dies of that signal).
void install_cleanup_signal_handlers();

}  // namespace lwir::io
