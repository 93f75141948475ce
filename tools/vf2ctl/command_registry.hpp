#pragma once
// vf2ctl sub-commands register themselves: each cmd_*.cpp adds its CLI11 sub-command(s) to the app.
// Exit codes (every command): 0 ok, 1 failed check / bad configuration, 2 usage error.
#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace vf2ctl {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitUsage = 2;

// Called once at start-up to add sub-commands; the callback given to the sub-command sets the exit code.
using CommandInstaller = std::function<void(CLI::App& app, int& exit_code)>;

std::vector<CommandInstaller>& installers();

struct Registrar {
  explicit Registrar(CommandInstaller f) { installers().push_back(std::move(f)); }
};

}  // namespace vf2ctl
