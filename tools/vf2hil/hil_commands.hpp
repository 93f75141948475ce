#pragma once
// vf2hil sub-commands register themselves (cmd_*.cpp in this folder, linked directly into the
// executable, so static registration is safe here). Exit codes: 0 ok, 1 a pass criterion failed, 2 usage,
// 3 the configuration was refused by the validator (nothing ran).
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace vf2hil {

using Installer = std::function<void(CLI::App& app, int& exit_code)>;
std::vector<Installer>& installers();
struct Registrar {
  explicit Registrar(Installer f) { installers().push_back(std::move(f)); }
};
// The HIL plots (plots/plot_run.py) of run directories holding telemetry.csv, by one python process
// (cmd_run.cpp). false when skipped (no python3-matplotlib) or when plot_run.py failed for any of them.
bool make_plots(const std::vector<std::string>& dirs);

}  // namespace vf2hil
