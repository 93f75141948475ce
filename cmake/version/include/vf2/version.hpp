#pragma once
// What this build of vf2 is: the project version, the short commit it was built from ("-dirty" when the
// tree had uncommitted changes, "unknown" outside git) and the CMake build type (cmake/Vf2Version.cmake).
#include <string>

namespace vf2 {

struct BuildInfo {
  const char* version;     // e.g. "0.1.0" (project(VERSION) in CMakeLists.txt)
  const char* commit;      // e.g. "7346d8c1a2b3"
  const char* build_type;  // e.g. "Release", "RelWithDebInfo"
};
[[nodiscard]] const BuildInfo& build_info();

// "vf2d 0.1.0 (commit 7346d8c1a2b3, Release)": the --version line of `program`.
[[nodiscard]] inline std::string version_line(const char* program) {
  const BuildInfo& b = build_info();
  return std::string(program) + " " + b.version + " (commit " + b.commit + ", " + b.build_type + ")";
}

}  // namespace vf2
