#include "test_helpers.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace lwir::test {

ScratchDirectory::ScratchDirectory(const std::string& label) {
  std::random_device random;
  path_ = std::filesystem::temp_directory_path() /
          ("lwir-test-" + label + "-" + std::to_string(getpid()) + "-" + std::to_string(random()));
  std::filesystem::create_directories(path_);
}

ScratchDirectory::~ScratchDirectory() {
  std::error_code error;
  std::filesystem::remove_all(path_, error);
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

CommandResult run_command(const std::string& command_line) {
  CommandResult result;
  FILE* pipe = popen((command_line + " 2>&1").c_str(), "r");
  if (!pipe) throw std::runtime_error("popen failed");
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe)) result.output += buffer.data();
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

bool wait_until(const std::function<bool()>& condition, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

BackgroundCommand::BackgroundCommand(const std::string& command_line) {
  std::random_device random;
  log_ = std::filesystem::temp_directory_path() /
         ("lwir-test-background-" + std::to_string(getpid()) + "-" + std::to_string(random()));
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    const std::string line = "exec " + command_line + " > '" + log_.string() + "' 2>&1";
    execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
}

BackgroundCommand::~BackgroundCommand() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  std::error_code error;
  std::filesystem::remove(log_, error);
}

std::string BackgroundCommand::output() const {
  std::ifstream in(log_);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void BackgroundCommand::kill(int signal) {
  if (pid_ > 0) ::kill(pid_, signal);
}

CommandResult BackgroundCommand::finish() {
  CommandResult result;
  if (pid_ <= 0) throw std::runtime_error("BackgroundCommand: already finished");
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.output = output();
  return result;
}

bool can_mount_tmpfs() {
  if (geteuid() != 0) return false;
  ScratchDirectory probe("mount-probe");
  const std::string where = probe.path().string();
  if (run_command("mount -t tmpfs -o size=1m tmpfs " + where).exit_code != 0) return false;
  run_command("umount " + where);
  return true;
}

std::string stage_binary(const std::string& stage) {
  return std::string(LWIR_BIN_DIR) + "/lwir-" + stage;
}

StageRun::StageRun(const std::string& label, const std::string& config_name)
    : scratch(label), config(scratch / config_name), artifacts(scratch / "artifacts") {}

std::string StageRun::command(const std::string& stage, const std::string& extra) const {
  return stage_binary(stage) + " --config " + config.string() + " --artifacts " +
         artifacts.string() + (extra.empty() ? "" : " " + extra);
}

CommandResult StageRun::run(const std::string& stage, const std::string& extra) const {
  return run_command(command(stage, extra));
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

nlohmann::json tiny_camera_config() {
  return nlohmann::json::parse(R"({
    "ura": {"q": 4, "width": 7, "height": 3},
    "geometry": {"mask_distance_um": 400},
    "mask": {"kind": "fzp"},
    "spectrum": {"nodes": 3},
    "simulation": {},
    "noise": {"relative_sigma": 0.0014},
    "tikhonov": {"mu_choice": "error"},
    "ustar": {"max_iterations": 200},
    "quality": {"kaist_root": ""}
  })");
}

nlohmann::json json_members(const std::string& members) {
  return nlohmann::json::parse("{" + members + "}");
}

}  // namespace lwir::test
