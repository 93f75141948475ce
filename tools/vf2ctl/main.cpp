// vf2ctl: the technician's tool (configurations, kinematics diagnostics, ports, flashing).
#include <cstdio>

#include "command_registry.hpp"

namespace vf2ctl {
std::vector<CommandInstaller>& installers() {
  static std::vector<CommandInstaller> list;
  return list;
}
}  // namespace vf2ctl

int main(int argc, char** argv) {
  CLI::App app{"vf2ctl — configuration, commissioning and diagnostics for the vf2 controller"};
  app.require_subcommand(1);
  int exit_code = vf2ctl::kExitOk;
  for (auto& install : vf2ctl::installers()) install(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // prints help, returns 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return vf2ctl::kExitUsage;
  }
  return exit_code;
}
