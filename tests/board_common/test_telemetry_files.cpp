// The site's rotating telemetry files (#15 point 3): bounded total size, oldest deleted first, and after
// a power cut at any step a segment is either absent or whole — checked on the simulated disk.
#include <catch2/catch.hpp>

#include <cstdio>
#include <set>

#include "simulated_disk.hpp"
#include "vf2/board/telemetry_files.hpp"

using namespace vf2::board;
using vf2::test::PowerCut;
using vf2::test::SimulatedDisk;

namespace {
const std::string kDir = "/var/lib/vf2/telemetry/session-1";
const std::string kHeader = "time_ns,tick\n";

// Row k: exactly 100 bytes, its number readable back.
std::string row(int k) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%06d,", k);
  std::string r = buf;
  r.append(99 - r.size(), 'x');
  return r + "\n";
}

TelemetryFilesLimits limits() {
  TelemetryFilesLimits l;
  l.segment_bytes = 1000;  // 10 rows per segment
  l.total_bytes = 3500;    // three segments (+ headers) fit, the fourth pushes the oldest out
  return l;
}

// Every indexed segment on `disk`: either absent, or the header followed by whole rows numbered
// consecutively; returns the row numbers found, in order.
std::vector<int> check_segments(SimulatedDisk& disk, const RotatingTelemetryFiles& files) {
  std::vector<int> rows;
  for (const auto& s : files.segments()) {
    const auto content = disk.read(files.segment_path(s.name));
    if (!content) continue;  // deleted, index not yet rewritten: allowed
    INFO(s.name);
    REQUIRE(content->size() == s.bytes);
    REQUIRE(content->rfind(kHeader, 0) == 0);
    std::size_t at = kHeader.size();
    while (at < content->size()) {
      if ((*content)[at] == '#') break;  // the footer
      REQUIRE(content->size() - at >= 100);
      const int k = std::stoi(content->substr(at, 6));
      REQUIRE(content->substr(at, 100) == row(k));
      if (!rows.empty()) REQUIRE(k == rows.back() + 1);
      rows.push_back(k);
      at += 100;
    }
  }
  return rows;
}
}  // namespace

TEST_CASE("Telemetry files: segments of whole rows, total bounded, oldest deleted first", "[telemetry-files]") {
  SimulatedDisk disk;
  RotatingTelemetryFiles files(disk, kDir, limits());
  files.begin(kHeader);
  for (int k = 0; k < 95; ++k) REQUIRE(files.write_row(row(k)));
  REQUIRE(files.end("# end\n"));
  // 10 segments were written (9 full + the last 5 rows with the footer); 3 fit the budget.
  REQUIRE(files.segments().size() == 3);
  CHECK(files.segments()[0].name == "telemetry-000007.csv");
  CHECK(files.segments()[2].name == "telemetry-000009.csv");
  CHECK(files.total_bytes() <= limits().total_bytes);
  for (int n = 0; n < 7; ++n) {
    char name[64];
    std::snprintf(name, sizeof name, "%s/telemetry-%06d.csv", kDir.c_str(), n);
    CHECK_FALSE(disk.has(name));
  }
  const std::vector<int> rows = check_segments(disk, files);
  REQUIRE(rows.size() == 25);
  CHECK(rows.front() == 70);
  CHECK(rows.back() == 94);
  const std::string last = *disk.read(files.segment_path("telemetry-000009.csv"));
  CHECK(last.substr(last.size() - 6) == "# end\n");
  // A new session in the same directory continues the numbering and the budget.
  RotatingTelemetryFiles again(disk, kDir, limits());
  REQUIRE(again.segments().size() == 3);
  again.begin(kHeader);
  for (int k = 95; k < 105; ++k) REQUIRE(again.write_row(row(k)));
  REQUIRE(again.segments().back().name == "telemetry-000010.csv");
  CHECK(again.segments().front().name == "telemetry-000008.csv");
}

TEST_CASE("Telemetry files: a power cut at every step leaves only whole segments, and nothing unindexed",
          "[telemetry-files][power-cut]") {
  auto write_all = [](SimulatedDisk& disk) {
    RotatingTelemetryFiles files(disk, kDir, limits());
    files.begin(kHeader);
    for (int k = 0; k < 60; ++k) (void)files.write_row(row(k));
    (void)files.end("# end\n");
  };
  SimulatedDisk dry;
  write_all(dry);
  const int steps = dry.steps();
  REQUIRE(steps > 40);
  int cuts = 0;
  for (int cut = 0; cut < steps; ++cut) {
    SimulatedDisk disk;
    disk.cut_before(cut);
    try {
      write_all(disk);
    } catch (const PowerCut&) {
    }
    REQUIRE(disk.cut());
    ++cuts;
    for (auto e : {SimulatedDisk::Entries::Visible, SimulatedDisk::Entries::Durable})
      for (auto c : {SimulatedDisk::Content::Visible, SimulatedDisk::Content::Durable}) {
        SimulatedDisk rebooted = disk.reboot(e, c);
        INFO("cut before step " << cut);
        RotatingTelemetryFiles files(rebooted, kDir, limits());
        CHECK(files.last_error().empty());
        (void)check_segments(rebooted, files);
        // No segment on the disk that the index does not know (it would never be rotated away).
        std::set<std::string> indexed;
        for (const auto& s : files.segments()) indexed.insert(s.name);
        for (int n = 0; n < 12; ++n) {
          char name[64];
          std::snprintf(name, sizeof name, "telemetry-%06d.csv", n);
          if (rebooted.has(files.segment_path(name))) CHECK(indexed.count(name) == 1);
        }
        // And the next session writes on.
        files.begin(kHeader);
        for (int k = 0; k < 10; ++k) REQUIRE(files.write_row(row(1000 + k)));
        CHECK(files.total_bytes() <= limits().total_bytes);
      }
  }
  CHECK(cuts == steps);
}

TEST_CASE("Telemetry files: limits that cannot hold one segment are refused", "[telemetry-files]") {
  SimulatedDisk disk;
  TelemetryFilesLimits l;
  l.segment_bytes = 1000;
  l.total_bytes = 999;
  CHECK_THROWS_WITH(RotatingTelemetryFiles(disk, kDir, l),
                    "telemetry files: the total size (999 bytes) must hold at least one segment (1000 bytes)");
}

TEST_CASE("Telemetry files, negative control: a segment written in place (no tmp + rename) is torn by a cut",
          "[telemetry-files][power-cut]") {
  SimulatedDisk disk;
  disk.cut_before(0);
  std::string content = kHeader;
  for (int k = 0; k < 10; ++k) content += row(k);
  try {
    disk.write(kDir + "/telemetry-000000.csv", content);
  } catch (const PowerCut&) {
  }
  SimulatedDisk rebooted = disk.reboot(SimulatedDisk::Entries::Visible, SimulatedDisk::Content::Visible);
  const auto torn = rebooted.read(kDir + "/telemetry-000000.csv");
  REQUIRE(torn);
  CHECK((torn->size() - kHeader.size()) % 100 != 0);  // half a row: what write_file_atomically prevents
}
