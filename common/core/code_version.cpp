#include "common/core/code_version.h"

#include <filesystem>
#include <fstream>

#ifndef LWIR_PROJECT_VERSION
#define LWIR_PROJECT_VERSION "0"
#endif

namespace lwir {

const std::string& code_version() {
  static const std::string version = [] {
    std::error_code error;
    const auto executable = std::filesystem::read_symlink("/proc/self/exe", error);
    if (!error) {
      std::ifstream in(executable.parent_path() / "code_version.txt");
      std::string line;
      if (in && std::getline(in, line) && !line.empty()) return line;
    }
    return std::string(LWIR_PROJECT_VERSION) + "+unknown";
  }();
  return version;
}

}  // namespace lwir
