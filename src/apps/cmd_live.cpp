// `teleassist live <trial.yaml> [options]`: the live teleoperation window. The window code is its
// own program, teleassist-live (src/live, linked with GLFW), found next to this executable and
// exec'd with the same arguments, so the batch program never links a windowing library. Without a
// display (DISPLAY unset) it exits 69 without starting anything.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"

namespace teleassist::apps {
namespace {

constexpr int kUnavailable = 69;  // EX_UNAVAILABLE: no display, or no teleassist-live

[[noreturn]] void Unavailable(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  std::fflush(stderr);
  std::_Exit(kUnavailable);
}

void RunLive(const std::vector<std::string>& args) {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    Unavailable("no display: set DISPLAY or run under xvfb-run");
  }
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path live = self.parent_path() / "teleassist-live";
  if (ec || !std::filesystem::exists(live)) {
    Unavailable("live: " + live.string() +
                " is missing (teleassist was built without GLFW: install libglfw3-dev and "
                "reconfigure)");
  }
  std::vector<std::string> owned = {live.string()};
  owned.insert(owned.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : owned) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  execv(live.c_str(), argv.data());
  Unavailable("live: cannot run " + live.string());
}

const CommandRegistrar kLive("live", [](CLI::App& program) {
  auto args = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = program.add_subcommand(
      "live",
      "Drive the master arm yourself in a window (GLFW) and see the remote scene through the "
      "delay; records the run as a trial folder and a recorded-operator CSV (teleassist live "
      "--help for the keys; exit 69 without a display)");
  cmd->prefix_command();
  cmd->allow_extras();
  cmd->callback([cmd, args] {
    *args = cmd->remaining();
    RunLive(*args);
  });
});

}  // namespace
}  // namespace teleassist::apps
