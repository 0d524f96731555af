#include "common/fft/fft_wisdom.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/core/errors.h"
#include "common/core/sha256.h"
#include "common/fft/fft.h"
#include "common/io/atomic_file.h"
#include "common/logging/log.h"

namespace lwir::fft {

namespace {

// The wisdom's entries, one per line (FFTW writes one plan a line between its header and the
// closing parenthesis): to tell whether planning added any.
std::set<std::string> wisdom_lines(const std::string& text) {
  std::set<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.insert(line);
  return lines;
}

constexpr const char* kHeaderPrefix = "lwir-fft-wisdom 1 ";

// The file's wisdom when its first line is this camera's header with the hash of the rest.
std::optional<std::string> wisdom_body(const std::filesystem::path& path,
                                       const std::string& camera_key, bool* exists = nullptr) {
  std::ifstream in(path, std::ios::binary);
  if (exists) *exists = bool(in);
  if (!in) return std::nullopt;
  std::string first_line;
  std::getline(in, first_line);
  std::ostringstream body;
  body << in.rdbuf();
  if (first_line != kHeaderPrefix + camera_key + " " + sha256_hex(body.str())) return std::nullopt;
  return body.str();
}

}  // namespace

bool is_wisdom_for(const std::filesystem::path& path, const std::string& camera_key) {
  return wisdom_body(path, camera_key).has_value();
}

WisdomFile::WisdomFile(std::filesystem::path path, std::string camera_key)
    : path_(std::move(path)), camera_key_(std::move(camera_key)) {
  const std::string lock_path = path_.string() + ".lock";
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0)
    throw RuntimeError(lock_path + ": cannot open the FFT wisdom lock: " + std::strerror(errno));
  while (::flock(lock_fd_, LOCK_EX) != 0)
    if (errno != EINTR) throw RuntimeError(lock_path + ": cannot lock: " + std::strerror(errno));
  // Only this camera's plans in the file, not those of cameras planned before in this process.
  forget_float_wisdom();
  bool exists = false;
  const auto body = wisdom_body(path_, camera_key_, &exists);
  if (!exists) return;
  if (!body) {
    logging::log_warning(
        "{}: not this camera's FFT wisdom (another camera's, an older build's, or damaged: its "
        "first line does not name this camera and the hash of the rest); measuring the plans "
        "again and replacing it",
        path_.string());
    replace_ = true;
  } else if (!import_float_wisdom(*body)) {
    logging::log_warning(
        "{}: damaged FFT wisdom (FFTW cannot read it); measuring the plans and "
        "replacing it",
        path_.string());
    forget_float_wisdom();
    replace_ = true;
  } else {
    loaded_ = *body;
  }
}

WisdomFile::~WisdomFile() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

std::string WisdomFile::save() {
  // Rewritten only when it is not this camera's complete set: rewriting changes its SHA-256, and
  // with it the identity of every column, checkpoint and shard made with it.
  const std::string exported = export_float_wisdom();
  const auto with_header = [&](const std::string& wisdom) {
    return kHeaderPrefix + camera_key_ + " " + sha256_hex(wisdom) + "\n" + wisdom;
  };
  std::string content = with_header(loaded_);
  const auto had = wisdom_lines(loaded_);
  bool complete = !loaded_.empty();
  for (const auto& line : wisdom_lines(exported))
    if (!had.count(line)) complete = false;
  if (replace_ || !complete || !std::filesystem::exists(path_)) {
    if (!loaded_.empty())
      logging::log_info("{}: planning added plans the file lacked; rewriting it", path_.string());
    content = with_header(exported);
    io::write_text_atomically(path_, content);
  }
  if (lock_fd_ >= 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
  return sha256_hex(content);
}

}  // namespace lwir::fft
