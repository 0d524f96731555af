#pragma once
// FFTW wisdom kept in a file beside a run (docs/simulation.md): measured plans
// (fft::Planning::measure) are the same in every process that imports this file before planning,
// so a column of F computed in any process of the run has the same bits. One file per camera
// (its FFT sizes): the first process measures the plans under an exclusive lock on it (others
// wait) and writes it; later ones only read it. The file's first line names the camera it is for
// and the SHA-256 of the rest ("lwir-fft-wisdom 1 <camera key> <sha256>"); a file of another
// camera, of an older build or damaged is not imported: the plans are measured again and the file
// is replaced, with a warning, so that its SHA-256 (which keys the column cache, checkpoints and
// shards) always names the plans used. A file that lacked some of the camera's plans is rewritten
// with them (under the lock, so every later process imports the complete set).
#include <filesystem>
#include <string>

namespace lwir::fft {

// Whether `path` holds wisdom written for this camera (its first line) and undamaged (the hash).
bool is_wisdom_for(const std::filesystem::path& path, const std::string& camera_key);

class WisdomFile {
 public:
  // Takes the lock (waiting for other holders) and imports the file when it is this camera's.
  // `camera_key`: what the FFT sizes follow from (the file name is a hash of it).
  WisdomFile(std::filesystem::path path, std::string camera_key);
  ~WisdomFile();
  WisdomFile(const WisdomFile&) = delete;
  WisdomFile& operator=(const WisdomFile&) = delete;

  // After planning: writes the file (atomically) if it did not exist, and releases the lock.
  // Returns the SHA-256 of the file's content.
  std::string save();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::string camera_key_;
  std::string loaded_;    // the imported wisdom (without the header); empty: none
  bool replace_ = false;  // the file exists but is not this camera's: write it anew
  int lock_fd_ = -1;
};

}  // namespace lwir::fft
