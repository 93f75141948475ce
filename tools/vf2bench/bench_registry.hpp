#pragma once
// Sub-commands of vf2bench register themselves here: one file per benchmark family, no central list.
// A benchmark that `vf2bench all` should run also registers a collector: the same measurement as its
// sub-command, returned as a Section (JSON results, targets, summary lines) instead of printed.
#include <functional>
#include <string>
#include <vector>

#include "bench_stats.hpp"

namespace vf2bench {

struct Command {
  std::string name;
  std::string help;
  // argv[0] is the sub-command name; returns the process exit code.
  std::function<int(int argc, char** argv)> run;
  // For `vf2bench all`: runs the benchmark at the suite's size. Empty: not part of the suite.
  std::function<Section(const SuiteOptions&)> collect;
  int suite_order = 0;  // position in `all` (lower first)
};

std::vector<Command>& registry();

struct Registrar {
  Registrar(std::string name, std::string help, std::function<int(int, char**)> run,
            std::function<Section(const SuiteOptions&)> collect = {}, int suite_order = 0) {
    registry().push_back(
        Command{std::move(name), std::move(help), std::move(run), std::move(collect), suite_order});
  }
};

// Text describing this machine (CPU model, cores, kernel) for the JSON reports.
std::string machine_description();

}  // namespace vf2bench
