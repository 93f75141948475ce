// vf2hil: `vf2hil list`, `vf2hil run NAME [--out DIR] [--seed N] [--quick]`, `vf2hil run --all --quick`.
#include <csignal>

#include "hil_commands.hpp"

namespace vf2hil {
std::vector<Installer>& installers() {
  static std::vector<Installer> list;
  return list;
}
}  // namespace vf2hil

int main(int argc, char** argv) {
  CLI::App app{"vf2hil — hardware-in-the-loop scenarios on the sim board (lockstep), with reports and plots"};
  app.require_subcommand(1);
  int exit_code = 0;
  for (auto& install : vf2hil::installers()) install(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  return exit_code;
}
