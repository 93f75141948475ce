#pragma once
// Sub-commands of vf2bench register themselves here: one file per benchmark family, no central list.
#include <functional>
#include <string>
#include <vector>

namespace vf2bench {

struct Command {
  std::string name;
  std::string help;
  // argv[0] is the sub-command name; returns the process exit code.
  std::function<int(int argc, char** argv)> run;
};

std::vector<Command>& registry();

struct Registrar {
  Registrar(std::string name, std::string help, std::function<int(int, char**)> run) {
    registry().push_back(Command{std::move(name), std::move(help), std::move(run)});
  }
};

// Text describing this machine (CPU model, cores, kernel) for the JSON reports.
std::string machine_description();

}  // namespace vf2bench
