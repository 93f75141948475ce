#pragma once
// What every CLI11-based vf2 tool's main() does with its command line, in one place: parse, and turn
// CLI11's parse errors into the tools' exit-code convention (0 ok, 1 failed, 2 usage error).
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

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

// A CLI11 check for whole-number options: the value must parse as a T (no fraction, no trailing
// text) and lie in [lo, hi]. One message for both ways of being wrong, with the option's name put in
// front by CLI11: "--poll-us: '5' is not a whole number in 20..100000". (CLI::Range alone checks the
// text as a double, so it lets 1.5 through to a conversion error and prints huge bounds as floats.)
template <class T>
[[nodiscard]] CLI::Validator whole_number(T lo, T hi) {
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        T value{};
        if (!CLI::detail::lexical_cast(text, value) || value < lo || value > hi)
          return "'" + text + "' is not a whole number in " + range;
        return {};
      },
      range);
}

}  // namespace vf2::tools
