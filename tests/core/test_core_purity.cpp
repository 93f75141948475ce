// The core must stay pure: no OS, threading, clock or I/O header anywhere under core/ (the config
// reader in core/config is init-time code and outside this rule: it is not part of vf2::core).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace {
const std::regex& forbidden_include() {
  static const std::regex forbidden(
      R"(^\s*#\s*include\s*<(unistd\.h|pthread\.h|sys/[^>]*|fcntl\.h|termios\.h|poll\.h|signal\.h|time\.h|dlfcn\.h|)"
      R"(iostream|fstream|sstream|istream|ostream|cstdio|stdio\.h|thread|mutex|shared_mutex|condition_variable|)"
      R"(future|chrono|ctime|filesystem|random|linux/[^>]*|net/[^>]*|netinet/[^>]*|arpa/[^>]*)>)");
  return forbidden;
}
}  // namespace

TEST_CASE("No file of vf2::core includes an OS or I/O header", "[purity]") {
  namespace fs = std::filesystem;
  const std::regex& forbidden = forbidden_include();
  std::vector<std::string> offenders;
  std::size_t files = 0;
  for (const char* sub : {"include", "src"}) {
    for (const auto& e : fs::recursive_directory_iterator(fs::path(VF2_CORE_DIR) / sub)) {
      if (!e.is_regular_file()) continue;
      const auto ext = e.path().extension().string();
      if (ext != ".hpp" && ext != ".cpp" && ext != ".h") continue;
      ++files;
      std::ifstream in(e.path());
      int n = 0;
      for (std::string line; std::getline(in, line);) {
        ++n;
        if (std::regex_search(line, forbidden)) offenders.push_back(e.path().string() + ":" + std::to_string(n) + ": " + line);
      }
    }
  }
  INFO("scanned " << files << " files");
  for (const auto& o : offenders) UNSCOPED_INFO(o);
  REQUIRE(files >= 5);
  REQUIRE(offenders.empty());
}

TEST_CASE("The purity scan itself catches a forbidden include", "[purity]") {
  const std::regex& forbidden = forbidden_include();
  REQUIRE(std::regex_search(std::string("#include <iostream>"), forbidden));
  REQUIRE(std::regex_search(std::string("  #  include <sys/socket.h>"), forbidden));
  REQUIRE(std::regex_search(std::string("#include <chrono>"), forbidden));
  REQUIRE_FALSE(std::regex_search(std::string("#include <Eigen/Core>"), forbidden));
  REQUIRE_FALSE(std::regex_search(std::string("#include <cmath>"), forbidden));
}
