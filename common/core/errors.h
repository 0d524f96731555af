#pragma once
// The two error kinds every stage distinguishes: a bad invocation or config (exit 2) and a failure
// while doing the work (exit 1), with the internal error as a kind of the second. The stage main
// wrapper maps them to exit codes; nothing in common/ throws another kind.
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

// A broken contract between modules (sizes that do not match, a value a parser should have
// refused): a bug, not the user's input. A RuntimeError, so exit 1; every config value is
// validated, naming its key, before it can reach one of these.
class InternalError : public RuntimeError {
 public:
  using RuntimeError::RuntimeError;
};

}  // namespace lwir
