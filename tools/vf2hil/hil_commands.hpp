#pragma once
// vf2hil sub-commands register themselves (cmd_*.cpp in this folder, linked directly into the
// executable, so static registration is safe here). Exit codes: 0 ok, 1 a pass criterion failed, 2 usage,
// 3 the configuration was refused by the validator (nothing ran).
#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace vf2hil {

using Installer = std::function<void(CLI::App& app, int& exit_code)>;
std::vector<Installer>& installers();
struct Registrar {
  explicit Registrar(Installer f) { installers().push_back(std::move(f)); }
};

}  // namespace vf2hil
