#pragma once
// Telemetry: one fixed-size TelemetryRecord per control tick, pushed by the RT side into an SPSC ring
// (never blocks: a full ring drops the record and counts it) and written to CSV by a non-RT writer
// thread. The CSV ends with a footer giving produced / written / dropped counts and two FNV-1a
// hashes — over every record produced (computed on the RT side, so drops do not change it) and over
// every record written — so lockstep runs can be compared bit for bit and a loss is never silent.
// The hashes leave out the host-timing fields (step_time_ns, wake_latency_ns).
//
// Units are SI (m, rad, m/s, rad/s, N, N·m, ns); a NaN means "not computed this tick".
#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <thread>

#include "vf2/core/field/field_params.hpp"
#include "vf2/core/types.hpp"
#include "vf2/hal/clock.hpp"
#include "vf2/rtos/fnv1a.hpp"
#include "vf2/rtos/spsc_ring.hpp"

namespace vf2::rtos {

using vf2::hal::Nanoseconds;
using Vec3Array = std::array<double, 3>;
using JointArray = std::array<double, static_cast<std::size_t>(vf2::kJoints)>;
inline constexpr std::size_t kTelemetryTargets = 3;  // AF pulls up to three points of the end-effector link
// One clearance per configured capsule, in [capsules] order (up to the controller's capacity).
inline constexpr std::size_t kTelemetryCapsules = static_cast<std::size_t>(vf2::field::kMaxCapsules);
using CapsuleArray = std::array<double, kTelemetryCapsules>;

struct TelemetryRecord {
  Nanoseconds time_ns = 0;          // tick wake-up time on the runner's clock
  std::uint64_t tick = 0;           // tick index, from 0
  Nanoseconds step_time_ns = 0;     // compute time of the controller step
  Nanoseconds wake_latency_ns = 0;  // wake − release of this tick
  std::uint8_t supervisor_state = 0;  // the safety supervisor's state code
  std::uint8_t mode = 0;              // Teleop / PathFollow / … code
  std::uint16_t flags = 0;            // output gates and inputs, bit meanings owned by the runtime
  std::uint32_t overruns = 0;         // cumulative overruns of the loop

  JointArray q{};            // virtual robot joint positions (rad; J7: m)
  JointArray qd{};           // joint speeds (rad/s; J7: m/s)
  JointArray q_command{};    // joint command sent to the arm
  JointArray joint_force{};  // Γ of the force-control model (N·m; J7: N)
  std::array<Vec3Array, kTelemetryTargets> target{};  // AF target points, base frame (m)
  double target_stream_length = 0.0;                  // m
  Vec3Array cursor_device{};   // h_p_a, haptic device frame (m)
  Vec3Array cursor_world{};    // 0_p_a after workspace mapping (m)
  Vec3Array force_attractive{};  // F_att (N)
  Vec3Array force_repulsive{};   // Σ F_rep over links (N)
  Vec3Array force_haptic{};      // F_h sent to the device, device frame (N)
  Vec3Array ee_position{};       // blasting spot ⁰p_e (frame 13, end of the stream), base frame (m)
  Vec3Array ee_direction{};      // stream direction ⁰n_e (z of frame 13, unit), base frame
  double ee_speed = 0.0;         // ‖ṗ_e‖ of the blasting spot (m/s)
  Vec3Array target_direction{};  // desired stream direction ⁰n_t (unit); NaN when the target has none
  CapsuleArray clearance_link{};  // minimum distance capsule i ([capsules] order) ↔ obstacle map, to D_min (m)
  double clearance_self = 0.0;      // minimum link ↔ link distance (m)
  double clearance_platform = 0.0;  // minimum link ↔ mobile platform distance (m)
  double clearance_min = 0.0;       // minimum of all the above (m)
  // Blast stream (nozzle exit → spot) ↔ nearest restricted point (m), the valve interlock's input; +inf
  // when none is within its watch radius, NaN when not measured (no restricted map, no step yet).
  double clearance_restricted = 0.0;
  // Teleop's interaction mode (boards/runtime teleop_targets.hpp): 0 = not in Teleop, 1 position,
  // 2 orientation, 3 stream-length, 4 six-dof.
  std::uint8_t teleop_mode = 0;
  // Blasted fraction (0..1) of the map's blast surface (issue 20, CoverageMap::coverage_fraction); NaN when
  // the control task has no coverage map.
  double coverage = 0.0;
};

// Whether a field is part of the controller's deterministic output (hashed) or a measurement of the
// host's timing (written to the CSV, not hashed: it differs between two otherwise identical runs).
enum class TelemetryFieldKind : std::uint8_t { kDeterministic, kHostTiming };

// Visits every field in CSV column order: f(name, suffix, value, kind) with value an integer or
// double of the field's own type. The CSV header, the CSV rows and the hash all come from this list.
template <typename F>
void for_each_telemetry_field(const TelemetryRecord& r, F&& f) {
  static constexpr const char* kJointSuffix[] = {"_1", "_2", "_3", "_4", "_5", "_6", "_7"};
  static constexpr const char* kAxis[] = {"_x", "_y", "_z"};
  static_assert(std::size(kJointSuffix) == static_cast<std::size_t>(vf2::kJoints));
  constexpr auto kDet = TelemetryFieldKind::kDeterministic;
  auto joints = [&f](std::string_view name, const JointArray& a) {
    for (std::size_t i = 0; i < a.size(); ++i) f(name, kJointSuffix[i], a[i], TelemetryFieldKind::kDeterministic);
  };
  static constexpr const char* kCapsuleSuffix[] = {"_1", "_2",  "_3",  "_4",  "_5",  "_6",  "_7",  "_8",
                                                   "_9", "_10", "_11", "_12", "_13", "_14", "_15", "_16"};
  static_assert(std::size(kCapsuleSuffix) == kTelemetryCapsules);
  auto vec3 = [&f](std::string_view name, const Vec3Array& a) {
    for (std::size_t i = 0; i < 3; ++i) f(name, kAxis[i], a[i], TelemetryFieldKind::kDeterministic);
  };
  f("time_ns", "", r.time_ns, kDet);
  f("tick", "", r.tick, kDet);
  f("step_time_ns", "", r.step_time_ns, TelemetryFieldKind::kHostTiming);
  f("wake_latency_ns", "", r.wake_latency_ns, TelemetryFieldKind::kHostTiming);
  f("supervisor_state", "", r.supervisor_state, kDet);
  f("mode", "", r.mode, kDet);
  f("flags", "", r.flags, kDet);
  f("overruns", "", r.overruns, kDet);
  joints("q", r.q);
  joints("qd", r.qd);
  joints("q_command", r.q_command);
  joints("joint_force", r.joint_force);
  static constexpr const char* kTargetName[] = {"target1", "target2", "target3"};
  static_assert(std::size(kTargetName) == kTelemetryTargets);
  for (std::size_t k = 0; k < kTelemetryTargets; ++k) vec3(kTargetName[k], r.target[k]);
  f("target_stream_length", "", r.target_stream_length, kDet);
  vec3("cursor_device", r.cursor_device);
  vec3("cursor_world", r.cursor_world);
  vec3("force_attractive", r.force_attractive);
  vec3("force_repulsive", r.force_repulsive);
  vec3("force_haptic", r.force_haptic);
  vec3("ee_position", r.ee_position);
  vec3("ee_direction", r.ee_direction);
  f("ee_speed", "", r.ee_speed, kDet);
  vec3("target_direction", r.target_direction);
  for (std::size_t i = 0; i < kTelemetryCapsules; ++i)
    f("clearance_link", kCapsuleSuffix[i], r.clearance_link[i], kDet);
  f("clearance_self", "", r.clearance_self, kDet);
  f("clearance_platform", "", r.clearance_platform, kDet);
  f("clearance_min", "", r.clearance_min, kDet);
  f("clearance_restricted", "", r.clearance_restricted, kDet);
  f("teleop_mode", "", r.teleop_mode, kDet);
  f("coverage", "", r.coverage, kDet);
}

// FNV-1a over the bytes of the kDeterministic fields in visiting order (padding and host timing are
// never hashed), so two lockstep runs with the same inputs hash equal.
void hash_telemetry_record(Fnv1a64& hash, const TelemetryRecord& record) noexcept;
// "time_ns,tick,…" (no newline).
[[nodiscard]] std::string telemetry_csv_header();
// One CSV row (no newline): integers in decimal, doubles with %.17g (round-trips exactly).
[[nodiscard]] std::string telemetry_csv_row(const TelemetryRecord& record);

struct TelemetrySummary {
  std::string path;
  std::uint64_t produced = 0;      // record() calls
  std::uint64_t written = 0;       // rows in the CSV
  std::uint64_t dropped = 0;       // refused by a full ring (never written)
  std::uint64_t write_errors = 0;  // rows the file refused (disk full, …): also not in the CSV
  std::uint64_t first_dropped_tick = 0;  // tick of the first dropped record (valid when dropped > 0)
  std::uint64_t produced_hash = Fnv1a64::kOffsetBasis;  // over all produced records
  std::uint64_t written_hash = Fnv1a64::kOffsetBasis;   // over the written rows
  [[nodiscard]] bool complete() const noexcept { return dropped == 0 && write_errors == 0 && written == produced; }
};

// Where the writer thread puts the CSV when it is not one plain file: e.g. the site's rotating files
// (boards/common telemetry_files.hpp). Called from the non-real-time writer only.
class TelemetrySink {
 public:
  virtual ~TelemetrySink() = default;
  // The CSV header line (with its '\n'), once, before any row.
  virtual void begin(std::string_view header) = 0;
  // One CSV row with its '\n'. false = the row is lost (counted as a write error).
  virtual bool write_row(std::string_view row) = 0;
  // At finish: the footer comment lines; writes out whatever is buffered. false = the tail was lost.
  virtual bool end(std::string_view footer) = 0;
};

class TelemetryRecorder {
 public:
  // ring_capacity: power of two (records held between the RT side and the writer).
  explicit TelemetryRecorder(std::size_t ring_capacity = 4096);
  ~TelemetryRecorder();
  TelemetryRecorder(const TelemetryRecorder&) = delete;
  TelemetryRecorder& operator=(const TelemetryRecorder&) = delete;

  // Creates/truncates the CSV and writes the header. Throws std::runtime_error naming the path and
  // the reason (init time). One file per recorder, opened before the first record (else
  // std::logic_error); without open() the recorder still counts and hashes (rows → write_errors).
  void open(const std::string& path);
  // The same, into a sink (kept by reference until finish()).
  void open(TelemetrySink& sink);

  // RT side (one producer): never blocks, never allocates. False (counted) when the ring is full.
  bool record(const TelemetryRecord& record) noexcept;

  // Non-RT: a writer thread that drains the ring every poll period.
  void start_writer(Nanoseconds poll_period = 5 * vf2::hal::kNsPerMs);
  // Synchronous alternative (lockstep, tests): writes everything pending now, returns the rows written.
  // Not while the writer thread runs.
  std::size_t drain();
  // Stops the writer, writes what is left and the footer, closes the file. Call after the producer
  // has stopped. Idempotent (later calls return the same summary).
  TelemetrySummary finish();

  // Live counters (any thread).
  [[nodiscard]] std::uint64_t produced() const noexcept { return produced_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t written() const noexcept { return written_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t produced_hash() const noexcept {
    return produced_hash_.load(std::memory_order_relaxed);
  }

 private:
  std::size_t write_pending();
  SpscRing<TelemetryRecord> ring_;
  std::FILE* file_ = nullptr;
  TelemetrySink* sink_ = nullptr;
  std::string path_;
  std::thread writer_;
  std::atomic<bool> stop_{false};
  bool finished_ = false;
  TelemetrySummary final_;
  // Producer side.
  Fnv1a64 producer_hash_state_;
  std::atomic<std::uint64_t> produced_hash_{Fnv1a64::kOffsetBasis};
  std::atomic<std::uint64_t> produced_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> first_dropped_tick_{0};
  // Writer side.
  Fnv1a64 written_hash_;
  std::atomic<std::uint64_t> written_{0};
  std::uint64_t write_errors_ = 0;
  std::string line_;
};

}  // namespace vf2::rtos
