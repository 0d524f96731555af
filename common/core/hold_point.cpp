#include "common/core/hold_point.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <string>
#include <thread>

namespace lwir {

void hold_point(const char* variable) {
  const char* marker = std::getenv(variable);
  if (marker == nullptr || *marker == '\0') return;
  static std::mutex mutex;
  static std::set<std::string> passed;
  {
    std::lock_guard lock(mutex);
    if (!passed.insert(variable).second) return;
  }
  std::ofstream(marker) << variable << '\n';
  while (std::filesystem::exists(marker))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

}  // namespace lwir
