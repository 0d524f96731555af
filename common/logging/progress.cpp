#include "common/logging/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "common/logging/log.h"

namespace lwir::logging {

std::string format_duration(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) return "?";
  const auto total = static_cast<long long>(std::llround(seconds));
  if (total < 60) return fmt::format("{}s", total);
  if (total < 3600) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{}h{:02}m", total / 3600, total / 60 % 60);
}

double estimate_remaining_seconds(std::uint64_t done, std::uint64_t total, double elapsed_seconds) {
  if (done == 0 || elapsed_seconds <= 0) return -1.0;
  if (done >= total) return 0.0;
  return elapsed_seconds * static_cast<double>(total - done) / static_cast<double>(done);
}

ProgressReporter::ProgressReporter(std::string task, std::uint64_t total, std::string unit,
                                   std::uint64_t already_done)
    : task_(std::move(task)),
      total_(total),
      unit_(std::move(unit)),
      already_done_(already_done),
      done_(already_done),
      mode_(isatty(STDERR_FILENO) ? Mode::bar : Mode::lines),
      line_interval_seconds_(5.0),
      start_(std::chrono::steady_clock::now()),
      last_report_(start_) {
  if (const char* mode = std::getenv("LWIR_PROGRESS")) {
    const std::string_view value(mode);
    if (value == "bar") mode_ = Mode::bar;
    if (value == "lines") mode_ = Mode::lines;
    if (value == "off") mode_ = Mode::off;
  }
  if (const char* interval = std::getenv("LWIR_PROGRESS_INTERVAL_S"))
    line_interval_seconds_ = std::max(0.0, std::atof(interval));
}

ProgressReporter::~ProgressReporter() {
  finish();
}

void ProgressReporter::advance(std::uint64_t count) {
  done_.fetch_add(count);
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_report_).count();
  const double throttle = mode_ == Mode::bar ? 0.1 : line_interval_seconds_;
  if (since_last >= throttle) report(false);
}

void ProgressReporter::finish() {
  report(true);
}

void ProgressReporter::report(bool final_report) {
  std::unique_lock lock(report_mutex_, std::try_to_lock);
  if (!final_report && !lock.owns_lock()) return;  // another thread is printing
  if (!lock.owns_lock()) lock.lock();
  if (finished_ || mode_ == Mode::off) return;
  const auto now = std::chrono::steady_clock::now();
  last_report_ = now;
  const std::uint64_t done = std::min(done_.load(), total_);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const std::uint64_t done_here = done - std::min(done, already_done_);
  const double rate = elapsed > 0 ? static_cast<double>(done_here) / elapsed : 0.0;
  const double remaining =
      estimate_remaining_seconds(done_here, total_ - std::min(total_, already_done_), elapsed);
  const double fraction = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  const std::string numbers = fmt::format(
      "{:3.0f}% {}/{} {} {:.3g} {}/s elapsed {} ETA {}", 100 * fraction, done, total_, unit_, rate,
      unit_, format_duration(elapsed), final_report ? "0s" : format_duration(remaining));
  if (mode_ == Mode::bar) {
    constexpr int kBarWidth = 28;
    const int filled = static_cast<int>(fraction * kBarWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kBarWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %s\x1b[K%s", task_.c_str(), bar.c_str(), numbers.c_str(),
                 final_report ? "\n" : "");
    std::fflush(stderr);
  } else {
    log_info("{}: {}", task_, numbers);
  }
  if (final_report) finished_ = true;
}

}  // namespace lwir::logging
