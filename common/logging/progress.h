#pragma once
// Progress with ETA on stderr for long work: a redrawn bar on a terminal, throttled plain lines
// otherwise (logs, make). LWIR_PROGRESS=bar|lines|off overrides the choice, and
// LWIR_PROGRESS_INTERVAL_S sets the seconds between plain lines (default 5).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace lwir::logging {

// "45s", "3m05s", "2h07m".
std::string format_duration(double seconds);
// Remaining time at the mean rate so far; negative when nothing is done yet.
double estimate_remaining_seconds(std::uint64_t done, std::uint64_t total, double elapsed_seconds);

class ProgressReporter {
 public:
  // `already_done` items (e.g. restored from a checkpoint) count as done but not towards the rate.
  ProgressReporter(std::string task, std::uint64_t total, std::string unit = "items",
                   std::uint64_t already_done = 0);
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  void advance(std::uint64_t count = 1);  // thread-safe
  void finish();                          // prints the final line once

 private:
  enum class Mode { bar, lines, off };
  void report(bool final_report);

  std::string task_;
  std::uint64_t total_;
  std::string unit_;
  std::uint64_t already_done_;
  std::atomic<std::uint64_t> done_;
  Mode mode_;
  double line_interval_seconds_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_report_;
  std::mutex report_mutex_;
  bool finished_ = false;
};

}  // namespace lwir::logging
