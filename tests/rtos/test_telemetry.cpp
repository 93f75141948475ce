// Telemetry recorder: CSV layout and contents, dropped records counted and reported, and the FNV-1a
// running hash that makes lockstep runs comparable bit for bit.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "vf2/rtos/fnv1a.hpp"
#include "vf2/rtos/telemetry.hpp"

using namespace vf2::rtos;

namespace {
std::string temp_path(const std::string& name) {
  return "/tmp/vf2_rtos_test_" + std::to_string(getpid()) + "_" + name + ".csv";
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  return out;
}

// A deterministic, field-by-field distinct record for tick k (what a lockstep run would produce).
TelemetryRecord make_record(std::uint64_t k) {
  TelemetryRecord r;
  r.time_ns = static_cast<std::int64_t>(k) * 1'000'000;
  r.tick = k;
  r.step_time_ns = 120'000 + static_cast<std::int64_t>(k);
  r.wake_latency_ns = 7'000;
  r.supervisor_state = 4;
  r.mode = 1;
  r.flags = 0x0105;
  r.overruns = 2;
  for (std::size_t j = 0; j < r.q.size(); ++j) {
    r.q[j] = 0.1 * static_cast<double>(j + 1) + 1e-3 * static_cast<double>(k);
    r.qd[j] = -0.01 * static_cast<double>(j);
    r.q_command[j] = r.q[j];
    r.joint_force[j] = 3.5;
  }
  for (std::size_t c = 0; c < r.clearance_link.size(); ++c) r.clearance_link[c] = 0.25 + 0.01 * static_cast<double>(c);
  r.target[0] = {1.0, 2.0, 3.0};
  r.target[2] = {-1.0, -2.0, -3.0};
  r.target_stream_length = 0.3;
  r.cursor_device = {0.01, -0.02, 0.03};
  r.cursor_world = {0.5, 0.6, 0.7};
  r.force_attractive = {1.0, 0.0, -1.0};
  r.force_repulsive = {0.0, 2.0, 0.0};
  r.force_haptic = {0.5, 0.25, 0.125};
  r.ee_position = {1.05, -0.25, 1.1};
  r.ee_direction = {1.0, 0.0, 0.0};
  r.ee_speed = 0.035;
  r.target_direction = {std::nan(""), std::nan(""), std::nan("")};
  r.clearance_self = 0.4;
  r.clearance_platform = std::nan("");
  r.clearance_min = 0.25;
  r.teleop_mode = 2;
  return r;
}
}  // namespace

TEST_CASE("FNV-1a 64 matches the published test vectors", "[rtos][telemetry][hash]") {
  Fnv1a64 empty;
  CHECK(empty.value() == 0xcbf29ce484222325ULL);
  Fnv1a64 a;
  a.update("a", 1);
  CHECK(a.value() == 0xaf63dc4c8601ec8cULL);
  Fnv1a64 foobar;
  foobar.update("foo", 3);
  foobar.update("bar", 3);  // running: same as hashing "foobar" at once
  CHECK(foobar.value() == 0x85944171f73967e8ULL);
}

TEST_CASE("Telemetry CSV header: one column per field, in record order", "[rtos][telemetry]") {
  const auto columns = split(telemetry_csv_header());
  // 8 scalars, 4 joint arrays of 7, 3 targets of 3, stream length, 5 vectors of 3, end effector (position,
  // direction, speed) and the target direction, 16 link clearances, 3, the restricted clearance, the teleop mode,
  // the coverage.
  CHECK(columns.size() == 8 + 4 * 7 + 3 * 3 + 1 + 5 * 3 + (3 + 3 + 1 + 3) + 16 + 3 + 1 + 1 + 1);  // 16: a clearance per capsule; + clearance_restricted, teleop_mode, coverage
  CHECK(columns[0] == "time_ns");
  CHECK(columns[1] == "tick");
  CHECK(columns[8] == "q_1");
  CHECK(columns[14] == "q_7");
  CHECK(columns[15] == "qd_1");
  CHECK(columns[36] == "target1_x");
  CHECK(columns[44] == "target3_z");
  CHECK(columns[45] == "target_stream_length");
  CHECK(columns[46] == "cursor_device_x");
  CHECK(columns[61] == "ee_position_x");
  CHECK(columns[66] == "ee_direction_z");
  CHECK(columns[67] == "ee_speed");
  CHECK(columns[68] == "target_direction_x");
  CHECK(columns[71] == "clearance_link_1");
  CHECK(columns[86] == "clearance_link_16");
  CHECK(columns[columns.size() - 4] == "clearance_min");
  CHECK(columns[columns.size() - 3] == "clearance_restricted");
  CHECK(columns[columns.size() - 2] == "teleop_mode");
  CHECK(columns.back() == "coverage");
}

TEST_CASE("Telemetry hash is FNV-1a over each deterministic field's bytes in column order",
          "[rtos][telemetry][hash]") {
  const TelemetryRecord r = make_record(3);
  // Independent reference: append the bytes of every field by hand, in the documented order.
  std::vector<unsigned char> bytes;
  auto put = [&bytes](const auto& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof v);
  };
  put(r.time_ns); put(r.tick);  // step_time_ns and wake_latency_ns measure the host: not hashed
  put(r.supervisor_state); put(r.mode); put(r.flags); put(r.overruns);
  for (double v : r.q) put(v);
  for (double v : r.qd) put(v);
  for (double v : r.q_command) put(v);
  for (double v : r.joint_force) put(v);
  for (const auto& t : r.target) for (double v : t) put(v);
  put(r.target_stream_length);
  for (double v : r.cursor_device) put(v);
  for (double v : r.cursor_world) put(v);
  for (double v : r.force_attractive) put(v);
  for (double v : r.force_repulsive) put(v);
  for (double v : r.force_haptic) put(v);
  for (double v : r.ee_position) put(v);
  for (double v : r.ee_direction) put(v);
  put(r.ee_speed);
  for (double v : r.target_direction) put(v);
  for (double v : r.clearance_link) put(v);
  put(r.clearance_self); put(r.clearance_platform); put(r.clearance_min); put(r.clearance_restricted); put(r.teleop_mode);
  put(r.coverage);
  CHECK(bytes.size() == 2 * 8 + 1 + 1 + 2 + 4 + (4 * 7 + 9 + 1 + 15 + 10 + 16 + 4) * 8 + 1 + 8);  // + teleop_mode, coverage
  Fnv1a64 reference;
  reference.update(bytes.data(), bytes.size());
  Fnv1a64 ours;
  hash_telemetry_record(ours, r);
  CHECK(ours.value() == reference.value());
}

TEST_CASE("Telemetry recorder writes header, one exact row per tick and a complete footer", "[rtos][telemetry]") {
  const std::string path = temp_path("rows");
  TelemetryRecorder recorder(16);
  recorder.open(path);
  for (std::uint64_t k = 0; k < 5; ++k) REQUIRE(recorder.record(make_record(k)));
  CHECK(recorder.drain() == 5);
  const TelemetrySummary s = recorder.finish();
  CHECK(s.produced == 5);
  CHECK(s.written == 5);
  CHECK(s.dropped == 0);
  CHECK(s.complete());
  CHECK(s.produced_hash == s.written_hash);
  CHECK(s.path == path);

  const auto lines = read_lines(path);
  REQUIRE(lines.size() == 1 + 5 + 2);
  CHECK(lines[0] == telemetry_csv_header());
  const auto row = split(lines[3]);  // tick 2
  const auto header = split(lines[0]);
  REQUIRE(row.size() == header.size());
  auto cell = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return row[i];
    return std::string("<no column " + name + ">");
  };
  CHECK(cell("time_ns") == "2000000");
  CHECK(cell("tick") == "2");
  CHECK(cell("flags") == "261");                    // 0x0105
  CHECK(cell("q_1") == "0.10200000000000001");      // 0.1 + 0.002, %.17g round-trips the double
  CHECK(std::stod(cell("q_1")) == make_record(2).q[0]);
  CHECK(cell("target3_y") == "-2");
  CHECK(cell("force_haptic_z") == "0.125");
  CHECK(cell("clearance_platform") == "nan");
  CHECK(cell("ee_position_y") == "-0.25");
  CHECK(cell("ee_speed") == "0.035000000000000003");  // %.17g of the double nearest 0.035
  CHECK(std::stod(cell("ee_speed")) == 0.035);
  CHECK(cell("target_direction_y") == "nan");
  CHECK(lines[6] == "# telemetry summary: produced=5 written=5 dropped=0 write_errors=0 (complete)");
  char hash_line[96];
  std::snprintf(hash_line, sizeof hash_line, "# fnv1a64: produced=0x%016llx written=0x%016llx",
                static_cast<unsigned long long>(s.produced_hash), static_cast<unsigned long long>(s.written_hash));
  CHECK(lines[7] == hash_line);
  CHECK(recorder.finish().written == 5);  // idempotent
  std::remove(path.c_str());
}

TEST_CASE("Telemetry recorder: records a full ring cannot keep are counted, reported and not written",
          "[rtos][telemetry]") {
  const std::string path = temp_path("drops");
  TelemetryRecorder recorder(4);
  recorder.open(path);
  int kept = 0;
  for (std::uint64_t k = 0; k < 10; ++k) kept += recorder.record(make_record(k)) ? 1 : 0;
  CHECK(kept == 4);
  CHECK(recorder.dropped() == 6);
  const TelemetrySummary s = recorder.finish();
  CHECK(s.produced == 10);
  CHECK(s.written == 4);
  CHECK(s.dropped == 6);
  CHECK(s.first_dropped_tick == 4);
  CHECK_FALSE(s.complete());
  CHECK(s.produced_hash != s.written_hash);
  const auto lines = read_lines(path);
  REQUIRE(lines.size() == 1 + 4 + 3);
  CHECK(lines[5] == "# telemetry summary: produced=10 written=4 dropped=6 write_errors=0 (INCOMPLETE)");
  CHECK(lines[6] == "# first dropped record: tick 4 (the ring was full; the writer fell behind)");
  std::remove(path.c_str());
}

TEST_CASE("Telemetry hash: identical runs hash identically, one ulp anywhere changes it", "[rtos][telemetry][hash]") {
  auto run = [](bool perturb) {
    TelemetryRecorder recorder(1024);  // no file: the produced hash alone
    for (std::uint64_t k = 0; k < 1000; ++k) {
      TelemetryRecord r = make_record(k);
      if (perturb && k == 777) r.force_haptic[1] = std::nextafter(r.force_haptic[1], 1.0);
      r.step_time_ns = perturb ? 1 : static_cast<std::int64_t>(k * 37 % 1000);  // host timing: not hashed
      recorder.record(r);
      recorder.drain();
    }
    return recorder.finish();
  };
  const auto a = run(false);
  const auto b = run(false);
  const auto c = run(true);
  CHECK(a.produced_hash == b.produced_hash);
  CHECK(a.written_hash == b.written_hash);
  CHECK(a.produced_hash != c.produced_hash);
  // Host timing alone differs between runs and must not change the hash.
  TelemetryRecorder x(4), y(4);
  TelemetryRecord rx = make_record(1), ry = make_record(1);
  rx.step_time_ns = 10;
  ry.step_time_ns = 99'999;
  ry.wake_latency_ns = 12'345;
  x.record(rx);
  y.record(ry);
  CHECK(x.produced_hash() == y.produced_hash());
  CHECK(a.write_errors == 1000);  // no file open: every row is reported as not written, never silently
}

TEST_CASE("Telemetry recorder with an RT producer thread and the writer thread: nothing lost silently",
          "[rtos][telemetry][threads]") {
  const std::string path = temp_path("threads");
  constexpr std::uint64_t kTicks = 50'000;
  TelemetryRecorder recorder(256);
  recorder.open(path);
  recorder.start_writer(1'000'000);
  std::thread producer([&] {
    for (std::uint64_t k = 0; k < kTicks; ++k) recorder.record(make_record(k));
  });
  producer.join();
  const TelemetrySummary s = recorder.finish();
  CHECK(s.produced == kTicks);
  CHECK(s.written + s.dropped == kTicks);
  CHECK(s.write_errors == 0);
  const auto lines = read_lines(path);
  const std::size_t footer = s.dropped > 0 ? 3 : 2;
  REQUIRE(lines.size() == 1 + s.written + footer);
  // Written rows are in tick order with no duplicates.
  std::uint64_t previous = 0;
  bool ordered = true;
  for (std::size_t i = 1; i <= s.written; ++i) {
    const std::uint64_t tick = std::stoull(split(lines[i])[1]);
    if (i > 1 && tick <= previous) ordered = false;
    previous = tick;
  }
  CHECK(ordered);
  std::remove(path.c_str());
}

TEST_CASE("Telemetry recorder refuses an unwritable path with a message naming it", "[rtos][telemetry]") {
  TelemetryRecorder recorder(4);
  CHECK_THROWS_WITH(recorder.open("/nonexistent-dir/vf2/telemetry.csv"),
                    Catch::Contains("/nonexistent-dir/vf2/telemetry.csv") && Catch::Contains("No such file"));
  // One file per recorder: a second open, or an open after records were taken, is a programming error.
  const std::string path = temp_path("reopen");
  TelemetryRecorder once(4);
  once.open(path);
  CHECK_THROWS_AS(once.open(path), std::logic_error);
  TelemetryRecorder late(4);
  late.record(make_record(0));
  CHECK_THROWS_AS(late.open(path), std::logic_error);
  once.finish();
  std::remove(path.c_str());
}

#include "vf2/hal/clock.hpp"
#include "vf2/rtos/executor.hpp"

namespace {
// A lockstep "controller": telemetry from the tick time only (plus host timing, which differs).
class RecordingTask final : public Task {
 public:
  RecordingTask(TelemetryRecorder& recorder, const LockstepRunner* runner) : recorder_(recorder), runner_(runner) {}
  void set_runner(const LockstepRunner* runner) { runner_ = runner; }
  void tick(Nanoseconds now) override {
    TelemetryRecord r = make_record(tick_);
    r.time_ns = now;
    r.tick = tick_++;
    r.q[2] = std::sin(static_cast<double>(now) * 1e-9);
    r.overruns = static_cast<std::uint32_t>(runner_->stats().counters.overruns);
    r.step_time_ns = static_cast<Nanoseconds>(tick_ * 13 % 7);
    recorder_.record(r);
    recorder_.drain();  // lockstep: the board drains synchronously, nothing is ever dropped
  }

 private:
  TelemetryRecorder& recorder_;
  const LockstepRunner* runner_;
  std::uint64_t tick_ = 0;
};

TelemetrySummary lockstep_run(const std::string& path) {
  vf2::hal::ManualClock clock(0);
  TelemetryRecorder recorder(8);
  recorder.open(path);
  RecordingTask task(recorder, nullptr);
  LockstepRunner runner(task, clock);
  task.set_runner(&runner);
  runner.run(2000);
  return recorder.finish();
}
}  // namespace

TEST_CASE("Two lockstep runs write the same telemetry, with equal hashes", "[rtos][telemetry][hash]") {
  const std::string a_path = temp_path("lockstep_a");
  const std::string b_path = temp_path("lockstep_b");
  const auto a = lockstep_run(a_path);
  const auto b = lockstep_run(b_path);
  CHECK(a.complete());
  CHECK(a.written == 2000);
  CHECK(a.produced_hash == b.produced_hash);
  CHECK(a.written_hash == a.produced_hash);
  const auto la = read_lines(a_path);
  const auto lb = read_lines(b_path);
  REQUIRE(la.size() == lb.size());
  CHECK(la == lb);
  std::remove(a_path.c_str());
  std::remove(b_path.c_str());
}
