// Every kept fuzz input (regressions/ and corpus/) through the exact entry logic of its libFuzzer target.
// A crash, sanitizer report or violated invariant (VF2_FUZZ_CHECK aborts) fails the run.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "vf2/fuzz/canopen.hpp"
#include "vf2/fuzz/config.hpp"
#include "vf2/fuzz/falcon_protocol.hpp"
#include "vf2/fuzz/flash_store.hpp"
#include "vf2/fuzz/line_protocol.hpp"
#include "vf2/fuzz/map_file.hpp"
#include "vf2/fuzz/point_import.hpp"

namespace {

namespace fs = std::filesystem;
using Entry = void (*)(const std::uint8_t*, std::size_t);

// Runs `entry` on every file of corpus/<target> and regressions/<target>; returns how many were run.
std::size_t replay(const std::string& target, Entry entry) {
  std::size_t count = 0;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(VF2_FUZZ_DIR) / kind / target;
    if (!fs::is_directory(dir)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      std::ifstream in(f, std::ios::binary);
      const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      INFO("input " << f.string());
      entry(bytes.data(), bytes.size());
      ++count;
    }
  }
  return count;
}

}  // namespace

TEST_CASE("fuzz regressions: line protocol", "[fuzz]") {
  CHECK(replay("line_protocol", vf2::fuzz::fuzz_line_protocol) > 0);
}
TEST_CASE("fuzz regressions: falcon protocol", "[fuzz]") {
  CHECK(replay("falcon_protocol", vf2::fuzz::fuzz_falcon_protocol) > 0);
}
TEST_CASE("fuzz regressions: canopen and the safety-I/O node", "[fuzz]") {
  CHECK(replay("canopen", vf2::fuzz::fuzz_canopen) > 0);
}
TEST_CASE("fuzz regressions: configuration loader", "[fuzz]") {
  CHECK(replay("config", vf2::fuzz::fuzz_config) > 0);
}
TEST_CASE("fuzz regressions: point-cloud importers", "[fuzz]") {
  CHECK(replay("point_import", vf2::fuzz::fuzz_point_import) > 0);
}
TEST_CASE("fuzz regressions: map file loader", "[fuzz]") {
  CHECK(replay("map_file", vf2::fuzz::fuzz_map_file) > 0);
}
TEST_CASE("fuzz regressions: flash store reader", "[fuzz]") {
  CHECK(replay("flash_store", vf2::fuzz::fuzz_flash_store) > 0);
}
