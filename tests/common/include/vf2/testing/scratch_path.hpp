#pragma once
// A scratch path for one test process: <temp>/vf2-test-<pid>/<name>. CTest runs the TEST_CASEs of one
// executable as separate processes two at a time (and other clones on the same machine share /tmp), so a
// fixed name such as /tmp/vf2_summary_pairs.json is written by two processes at once and one test reads the
// other's file (issue 16: "self min 0.0123 m expected, got null" in one of three clean clones). The process
// id keeps every process's files apart. The directory is created on first use and removed when the process
// exits (telemetry CSVs are megabytes; one directory per CTest process would pile up), unless the
// environment sets VF2_KEEP_TEST_FILES (to look at a failed run's files).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace vf2::testing {

namespace detail {
struct ScratchDir {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vf2-test-" + std::to_string(static_cast<long>(::getpid())));
  ScratchDir() { std::filesystem::create_directories(dir); }
  ~ScratchDir() {
    std::error_code ec;  // never throw from a destructor at exit
    if (std::getenv("VF2_KEEP_TEST_FILES") == nullptr) std::filesystem::remove_all(dir, ec);
  }
};
}  // namespace detail

inline std::string scratch_path(const std::string& name) {
  static const detail::ScratchDir scratch;
  return (scratch.dir / name).string();
}

}  // namespace vf2::testing
