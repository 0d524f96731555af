#include "common/fft/fft_wisdom.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/core/sha256.h"
#include "common/fft/fft.h"
#include "common/io/atomic_file.h"

namespace lwir::fft {

WisdomFile::WisdomFile(std::filesystem::path path) : path_(std::move(path)) {
  const std::string lock_path = path_.string() + ".lock";
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0)
    throw std::runtime_error(lock_path + ": cannot open the FFT wisdom lock: " +
                             std::strerror(errno));
  while (::flock(lock_fd_, LOCK_EX) != 0)
    if (errno != EINTR)
      throw std::runtime_error(lock_path + ": cannot lock: " + std::strerror(errno));
  std::ifstream in(path_, std::ios::binary);
  if (in) {
    std::ostringstream text;
    text << in.rdbuf();
    loaded_ = text.str();
    if (!import_float_wisdom(loaded_))
      throw std::runtime_error(path_.string() +
                               ": not FFTW wisdom of this FFTW build (remove it to re-measure)");
  }
}

WisdomFile::~WisdomFile() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

std::string WisdomFile::save() {
  // Written once: a file that exists already holds every plan of its camera (the same sizes are
  // planned each time), and rewriting it would change the plans' identity under the columns
  // cached with it.
  std::string content = loaded_;
  if (!std::filesystem::exists(path_)) {
    content = export_float_wisdom();
    io::write_text_atomically(path_, content);
  }
  if (lock_fd_ >= 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
  return sha256_hex(content);
}

}  // namespace lwir::fft
