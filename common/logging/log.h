#pragma once
// Logging on stderr, prefixed with the running stage's name: "[ura] message".
#include <fmt/format.h>

#include <string>

namespace lwir::logging {

void set_log_prefix(std::string prefix);
void log_line(const std::string& level, const std::string& message);

template <class... Args>
void log_info(fmt::format_string<Args...> format, Args&&... args) {
  log_line("", fmt::format(format, std::forward<Args>(args)...));
}
template <class... Args>
void log_warning(fmt::format_string<Args...> format, Args&&... args) {
  log_line("warning: ", fmt::format(format, std::forward<Args>(args)...));
}
template <class... Args>
void log_error(fmt::format_string<Args...> format, Args&&... args) {
  log_line("error: ", fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace lwir::logging
