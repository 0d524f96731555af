#pragma once
// Shared by the unit tests: scratch directories and running stage executables.
#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace lwir::test {

// A fresh empty directory under the system temp dir, removed when the object dies.
class ScratchDirectory {
 public:
  explicit ScratchDirectory(const std::string& label);
  ~ScratchDirectory();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

void write_text(const std::filesystem::path& path, const std::string& text);
// The whole file ("" when it cannot be read).
std::string read_text(const std::filesystem::path& path);

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};
// Runs a shell command line, capturing output.
CommandResult run_command(const std::string& command_line);
// Waits until `condition()` holds, checking every 20 ms; false once `seconds` have passed. The
// deadline only bounds how long a failure takes to report: a test waits for a state the process
// under test holds (a hold point, a held lock), never for a window that a slow machine could miss.
bool wait_until(const std::function<bool()>& condition, double seconds = 600);

// A shell command line running beside the test, its stdout and stderr in a file.
class BackgroundCommand {
 public:
  explicit BackgroundCommand(const std::string& command_line);
  ~BackgroundCommand();  // kills (SIGKILL) and reaps a command still running
  BackgroundCommand(const BackgroundCommand&) = delete;
  BackgroundCommand& operator=(const BackgroundCommand&) = delete;
  std::string output() const;  // what it has printed so far
  void kill(int signal);
  CommandResult finish();  // waits for it to end

 private:
  pid_t pid_ = -1;
  std::filesystem::path log_;
};

// Path of build/bin/lwir-<stage>.
std::string stage_binary(const std::string& stage);

// A run of the stage executables as a user makes one: a scratch folder holding the run's
// config file and its artifact directory.
struct StageRun {
  StageRun(const std::string& label, const std::string& config_name);
  ScratchDirectory scratch;
  std::filesystem::path config, artifacts;
  // `lwir-<stage> --config <config> --artifacts <artifacts> <extra>`.
  std::string command(const std::string& stage, const std::string& extra = "") const;
  CommandResult run(const std::string& stage, const std::string& extra = "") const;
};

// The tiny test camera up to the U* fit (q = 4: 7 x 3 cells, a 13 x 5-cell mask 0.4 mm above
// the sensor, 3 spectral nodes, 200 L-BFGS iterations): stage tests patch in their own keys and
// sections (`merge_patch`, or `config["section"]["key"] = value`).
nlohmann::json tiny_camera_config();
// The JSON object `{<members>}` of a fragment such as R"("terms": 2, "pack": true)".
nlohmann::json json_members(const std::string& members);

// A test that cannot run here says so: ctest counts a test whose output holds this marker as
// skipped (SKIP_REGULAR_EXPRESSION in tests/CMakeLists.txt), never as passed.
#define LWIR_SKIP(reason) WARN("LWIR-SKIPPED: " << reason)

// Whether this process may mount file systems (root in CI); the fault-injection tests need it.
bool can_mount_tmpfs();

}  // namespace lwir::test
