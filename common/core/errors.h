#pragma once
// The two error kinds every stage distinguishes: a bad invocation or config (exit 2) and a failure
// while doing the work (exit 1). The stage main wrapper maps them to exit codes.
#include <stdexcept>
#include <string>

namespace lwir {

// Bad command line, config file or config value. Exit code 2; no artifact is touched.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Anything that goes wrong while running: unreadable input, mismatched artifact, numerics. Exit 1.
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace lwir
