// Hostile input: random mutations of every good fixture. An importer must either refuse with ImportError
// or return only finite points — never crash, hang, over-allocate or throw anything else.
#include <catch2/catch.hpp>

#include <fstream>
#include <random>
#include <sstream>

#include "vf2/board/point_import.hpp"

using namespace vf2::board;

namespace {
std::string read_fixture(const std::string& name) {
  std::ifstream f(std::string(VF2_BOARD_FIXTURES) + "/" + name, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("importers survive random mutations of every good fixture") {
  std::mt19937 rng(20261213);
  const char* names[] = {"cloud_ascii.pcd", "cloud_binary.pcd",   "cloud_binary_compressed.pcd", "cloud_binary_f8.pcd",
                         "cloud_ascii.ply", "cloud_binary.ply",   "cloud.xyz",                   "cloud.csv",
                         "cloud_cloudcompare.txt"};
  const char interesting[] = {'\0', '\n', ' ', '9', '-', '.', 'e', ',', '\xff', '\x7f', 'x', '#'};
  for (const char* name : names) {
    const std::string good = read_fixture(name);
    REQUIRE_FALSE(good.empty());
    const CloudFormat fmt = *format_from_path(name);
    int refused = 0;
    for (int trial = 0; trial < 1500; ++trial) {
      std::string b = good;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits; ++e) {
        const std::size_t at = rng() % b.size();
        switch (rng() % 4) {
          case 0: b[at] = static_cast<char>(rng() & 0xff); break;
          case 1: b[at] = interesting[rng() % sizeof interesting]; break;
          case 2: b.erase(at, 1 + rng() % 8); break;
          default: b.insert(at, std::string(1 + rng() % 8, interesting[rng() % sizeof interesting])); break;
        }
        if (b.empty()) b = "x";
      }
      try {
        const ImportedCloud c = import_cloud(b, fmt, name);
        for (const auto& p : c.points) REQUIRE(p.allFinite());
        REQUIRE(c.points.size() <= b.size());  // a point costs at least a byte: nothing invented
      } catch (const ImportError&) {
        ++refused;
      }
    }
    INFO(name << ": " << refused << " of 1500 mutations refused");
    CHECK(refused > 0);
  }
}
