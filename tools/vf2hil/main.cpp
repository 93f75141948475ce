// vf2hil: `vf2hil list`, `vf2hil run NAME [--out DIR] [--seed N] [--quick]`, `vf2hil run --all --quick`.
#include <csignal>

#include "hil_commands.hpp"
#include "vf2/tools/cli_main.hpp"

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
  if (const auto code = vf2::tools::parse_command_line(app, argc, argv)) return *code;  // --help, usage error
  return exit_code;
}
