// vf2ctl: the technician's tool (configurations, kinematics diagnostics, ports, flashing).
#include <cstdio>

#include "command_registry.hpp"
#include "vf2/tools/cli_main.hpp"
#include "vf2/version.hpp"

namespace vf2ctl {
std::vector<CommandInstaller>& installers() {
  static std::vector<CommandInstaller> list;
  return list;
}
}  // namespace vf2ctl

int main(int argc, char** argv) {
  CLI::App app{"vf2ctl — configuration, commissioning and diagnostics for the vf2 controller"};
  app.require_subcommand(1);
  app.set_version_flag("--version", vf2::version_line("vf2ctl"), "print the version, the commit and the build type, and exit");
  int exit_code = vf2ctl::kExitOk;
  for (auto& install : vf2ctl::installers()) install(app, exit_code);
  static_assert(vf2ctl::kExitUsage == vf2::tools::kExitUsage);
  if (const auto code = vf2::tools::parse_command_line(app, argc, argv)) return *code;  // --help, usage error
  return exit_code;
}
