#include "common/logging/log.h"

#include <cstdio>
#include <mutex>

namespace lwir::logging {
namespace {
std::mutex g_log_mutex;
std::string g_prefix;
}  // namespace

void set_log_prefix(std::string prefix) {
  std::lock_guard lock(g_log_mutex);
  g_prefix = std::move(prefix);
}

void log_line(const std::string& level, const std::string& message) {
  std::lock_guard lock(g_log_mutex);
  const std::string line = (g_prefix.empty() ? "" : "[" + g_prefix + "] ") + level + message + "\n";
  std::fputs(line.c_str(), stderr);
}

}  // namespace lwir::logging
