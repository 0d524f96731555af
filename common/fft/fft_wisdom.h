#pragma once
// FFTW wisdom kept in a file beside a run (docs/simulation.md): measured plans
// (fft::Planning::measure) are the same in every process that imports this file before planning,
// so a column of F computed in any process of the run has the same bits. One file per camera
// (its FFT sizes): the first process measures the plans under an exclusive lock on it (others
// wait) and writes it; later ones only read it.
#include <filesystem>
#include <string>

namespace lwir::fft {

class WisdomFile {
 public:
  // Takes the lock (waiting for other holders) and imports the file when it exists; a file FFTW
  // rejects is a runtime error naming it.
  explicit WisdomFile(std::filesystem::path path);
  ~WisdomFile();
  WisdomFile(const WisdomFile&) = delete;
  WisdomFile& operator=(const WisdomFile&) = delete;

  // After planning: writes the file (atomically) if it did not exist, and releases the lock.
  // Returns the SHA-256 of the file's content.
  std::string save();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::string loaded_;
  int lock_fd_ = -1;
};

}  // namespace lwir::fft
