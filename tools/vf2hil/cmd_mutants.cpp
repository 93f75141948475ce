// vf2hil mutants: the mutation test of the safety logic. The mutants live in their own executable,
// vf2hil_mutants (tools/vf2hil/mutants/), built with the mutation points switched on; this command runs it,
// so the vf2hil binary itself — like every production library — contains no mutation hook.
#include <cstdio>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

#include "hil_commands.hpp"

namespace vf2hil {
namespace {

const Registrar mutants_registrar([](CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("mutants", "mutation test: broken variants of the supervisor, gates and drivers' fail-safe paths, each through the fault campaign");
  auto quick = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  auto out = std::make_shared<std::string>("hil-out/mutants");
  cmd->add_flag("--quick", *quick, "the CI size: 25 seeds per mutant (default 100)");
  cmd->add_flag("--json", *json, "print {\"mutants\": N, \"killed\": K, \"survivors\": [names], …}");
  cmd->add_option("--out", *out, "scratch directory of the campaign runs");
  cmd->callback([=, &exit_code] {
    std::vector<std::string> args{VF2HIL_MUTANTS_BIN};
    if (*quick) args.emplace_back("--quick");
    if (*json) args.emplace_back("--json");
    args.emplace_back("--out");
    args.push_back(*out);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::fflush(stdout);
    ::execv(argv[0], argv.data());
    std::fprintf(stderr, "vf2hil mutants: cannot run the mutant runner %s (built with vf2hil: cmake --build … --target vf2hil_mutants)\n",
                 VF2HIL_MUTANTS_BIN);
    exit_code = 2;
  });
});

}  // namespace
}  // namespace vf2hil
