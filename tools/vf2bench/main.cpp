// vf2bench: `vf2bench <command> [options]`; `vf2bench --help` lists the commands.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <sys/utsname.h>
#include <thread>

#include "bench_registry.hpp"

namespace vf2bench {

std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}

std::string machine_description() {
  std::string cpu = "unknown cpu";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  utsname u{};
  uname(&u);
  return cpu + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores, " + u.sysname + " " +
         u.release;
}

}  // namespace vf2bench

int main(int argc, char** argv) {
  auto& cmds = vf2bench::registry();
  std::sort(cmds.begin(), cmds.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::printf("usage: vf2bench <command> [options]   (vf2bench <command> --help for its options)\n\ncommands:\n");
    for (const auto& c : cmds) std::printf("  %-10s %s\n", c.name.c_str(), c.help.c_str());
    return argc < 2 ? 2 : 0;
  }
  for (const auto& c : cmds)
    if (c.name == argv[1]) return c.run(argc - 1, argv + 1);
  std::fprintf(stderr, "vf2bench: unknown command '%s' (see vf2bench --help)\n", argv[1]);
  return 2;
}
