#pragma once
// What every CLI11-based vf2 tool's main() does with its command line, in one place: parse, and turn
// CLI11's parse errors into the tools' exit-code convention (0 ok, 1 failed, 2 usage error).
#include <CLI/CLI.hpp>

#include <optional>

namespace vf2::tools {

inline constexpr int kExitUsage = 2;

// Parses argv into `app` (sub-command callbacks run inside). Returns nothing when the tool should go
// on; otherwise the code main() returns: 0 after --help / --help-all (CLI11 has printed the help),
// kExitUsage after any other parse error (CLI11 has printed the error and where to find help).
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int printed = app.exit(e);  // 0 for the CLI::Success family (help), non-zero for errors
    return printed == 0 ? 0 : kExitUsage;
  }
  return std::nullopt;
}

}  // namespace vf2::tools
