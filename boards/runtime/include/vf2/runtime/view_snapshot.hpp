#pragma once
// What the operator's view shows, one fixed-size copy per control tick (DESIGN.md §7): the control task
// writes it into a seqlock (no mutex, no allocation, a bounded copy); the viewer server and the MCAP
// recorder (tools/viewer) sample it on their own non-real-time threads. A slow reader never slows the tick.
//
// Units are SI (m, N, ns) in the base frame of the robot unless a field says otherwise.
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <vector>

#include "vf2/core/controller.hpp"
#include "vf2/core/coverage.hpp"
#include "vf2/core/supervisor.hpp"
#include "vf2/hal/clock.hpp"
#include "vf2/rtos/seqlock.hpp"
#include "vf2/rtos/spsc_ring.hpp"

namespace vf2::runtime {

class ControlApp;

inline constexpr std::size_t kViewFrames = static_cast<std::size_t>(kMaxFrames) + 1;  // frame 0 = base
inline constexpr std::size_t kViewCapsules = static_cast<std::size_t>(field::kMaxCapsules);

struct ViewCapsule {
  std::array<double, 3> a{}, b{};  // axis endpoints (m)
  double radius = 0.0;             // D_min (m)
  double clearance = 0.0;          // distance beyond D_min to the nearest obstacle point (m), valid when found
  std::array<double, 3> link_point{}, obstacle_point{};  // the nearest pair, valid when found
  std::array<double, 3> force{};   // this capsule's repulsive force (N)
  bool found = false;              // an obstacle point within its influence radius
  std::array<char, 24> name{};
};

struct ViewSnapshot {
  std::int64_t time_ns = 0;  // the tick's time on the runner's clock
  std::uint64_t tick = 0;
  std::uint8_t state = 0;    // SafetyState
  std::uint8_t reason = 0;   // SafetyReason of the last transition
  // Gates and inputs of this tick.
  bool drive_enable = false, blast_valve = false, haptic_force_on = false, motion = false;
  bool estop_ok = false, heartbeat_ok = false, haptic_ok = false, robot_link_ok = false, enable_held = false;
  std::uint8_t haptic_state = 0;  // hal::HapticState
  std::uint8_t robot_health = 0;  // hal::LinkHealth
  std::uint32_t robot_error = 0;
  std::uint64_t robot_commands = 0, estop_events = 0, intrusion_ticks = 0;
  std::uint64_t overruns = 0;     // in the supervisor's one-second window
  // Timing of the runner, written by the board (ViewPublisher::note_timing), ns.
  std::int64_t tick_p50_ns = 0, tick_p99_ns = 0, tick_max_ns = 0;
  std::uint64_t runner_overruns = 0;
  bool timing_known = false;

  std::int32_t frame_count = 0;  // frames[0..frame_count] valid
  std::array<std::array<double, 7>, kViewFrames> frames{};  // x y z, quaternion x y z w: ⁰T_k
  std::int32_t capsule_count = 0;
  std::array<ViewCapsule, kViewCapsules> capsules{};
  double clearance_self = 0.0, clearance_platform = 0.0;

  std::array<double, 3> cursor_world{}, target{}, ee_position{}, ee_direction{};
  std::array<double, 3> nozzle{};  // where the stream leaves the nozzle: ⁰p_e − q7·⁰n_e
  double stream_length = 0.0;      // q7 (m)
  // Teleop's interaction mode, telemetry_code(TeleopMode) of teleop_targets.hpp: 0 = not in Teleop.
  std::uint8_t teleop_mode = 0;
  double teleop_stream_length = 0.0;  // the operator's l_s (q7 held or set) in Teleop (m)
  std::array<double, 3> force_attractive{}, force_repulsive{};  // Σ, base frame (N)
  std::array<double, 3> force_haptic{};                          // F_h to the device, device frame (N)
  double force_haptic_norm = 0.0;
  // The workspace mapping's box (4.25–4.29): centre 0_p_h, the device's reach × k_sc, its rotation.
  std::array<double, 3> mapping_origin{};
  std::array<double, 4> mapping_rotation{0, 0, 0, 1};  // quaternion x y z w
  double mapping_half_size = 0.0, k_sc = 0.0;
  std::uint64_t map_generation = 0;  // ViewPublisher::set_map calls so far
  // Issue 20: the blast-valve interlock against restricted surfaces, and the blasting coverage.
  bool valve_interlocked = false;     // the interlock holds the valve shut this tick
  double restricted_distance = 0.0;   // m, what the interlock judged; NaN = not measured (no restricted map)
  std::uint64_t interlock_trips = 0;
  double coverage = 0.0;              // blasted fraction 0..1 of the blast surface; NaN = no coverage map
  std::uint64_t coverage_voxels = 0, coverage_blasted = 0, coverage_over = 0;
  std::uint64_t coverage_changes = 0; // CoverageMap::status_changes(): the per-voxel picture changed when this does
};
static_assert(std::is_trivially_copyable_v<ViewSnapshot>);

// One map point cloud, for the viewer (float is plenty for display).
struct ViewMap {
  std::vector<std::array<float, 3>> points;
  std::uint64_t generation = 0;
};

// The coverage voxels and the restricted points, for the viewer: what ViewPublisher::set_coverage and
// set_restricted were given. The status bytes are read live from the CoverageMap (its relaxed atomics).
struct ViewCoverage {
  std::vector<std::array<float, 3>> centres;       // coverage voxel centres (m), constant after load
  std::vector<std::uint8_t> status;                // CoverageStatus per voxel, as read (coverage_status())
  std::vector<std::array<float, 3>> restricted;    // the map's restricted points (m)
  std::uint64_t changes = 0;                       // CoverageMap::status_changes() when status was read
  bool have_coverage = false;
};

// Between the control task and the view's readers. publish() runs on the control thread: a seqlock
// store of the newest snapshot every tick and, every `record_period` of the tick clock, a push into a
// bounded ring for the recorder (full = dropped and counted, never waited for). Everything else runs on
// non-real-time threads.
class ViewPublisher {
 public:
  // record_period: how often (tick clock) a snapshot is queued for the recorder; 0 = never.
  explicit ViewPublisher(hal::Nanoseconds record_period = 0, std::size_t record_capacity = 2048);

  // Control thread, every tick (ControlApp::tick, when set_view was called): no allocation, no lock.
  void publish(hal::Nanoseconds now, const ControlApp& app, const SupervisorInputs& in) noexcept;

  // Board monitor (any non-RT thread): the runner's timing, copied into the next snapshots.
  void note_timing(std::int64_t p50_ns, std::int64_t p99_ns, std::int64_t max_ns, std::uint64_t overruns) noexcept;
  // Non-RT: the map now in use (at start and on every swap): a copy for the viewer.
  void set_map(const std::vector<std::array<float, 3>>& points);

  // Readers (non-RT).
  [[nodiscard]] bool latest(ViewSnapshot& out) const noexcept { return latest_.read(out, 10'000); }
  [[nodiscard]] std::uint64_t published() const noexcept { return latest_.version() - 1; }
  // The recorder's single consumer.
  bool next_recorded(ViewSnapshot& out) noexcept { return ring_.try_pop(out); }
  // Snapshots queued for the recorder now, and the ring's size: a lockstep loop (not real time) waits
  // for the recorder when the ring is half full, so a lockstep recording loses nothing.
  [[nodiscard]] std::size_t recorded_pending() const noexcept { return ring_.size_approx(); }
  [[nodiscard]] std::size_t recorded_capacity() const noexcept { return ring_.capacity(); }
  [[nodiscard]] std::uint64_t recorded_dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t map_generation() const noexcept { return map_generation_.load(std::memory_order_acquire); }
  // A copy of the current map (non-RT, takes the map lock shared only with set_map).
  [[nodiscard]] ViewMap map() const;
  // Init (before the runner starts, after CoverageMap::load): the coverage map whose status bytes the
  // viewer reads (nullptr = none), and the restricted points to draw in their own colour.
  void set_coverage(const CoverageMap* coverage);
  // Non-RT, when the runner has stopped and before the CoverageMap is destroyed: its status bytes are
  // copied once more and kept, so later readers (the recorder's last picture) see the end, never freed memory.
  void detach_coverage();
  void set_restricted(const std::vector<std::array<float, 3>>& points);
  // Non-RT: the voxel centres, the restricted points and a fresh read of every status byte. The bytes
  // are relaxed atomics written by the tick for its footprint's voxels only: no lock with the tick.
  [[nodiscard]] ViewCoverage coverage() const;
  // Non-RT: CoverageMap::status_changes() now (0 without a coverage map).
  [[nodiscard]] std::uint64_t coverage_changes() const;

 private:
  rtos::Seqlock<ViewSnapshot> latest_;
  rtos::SpscRing<ViewSnapshot> ring_;
  hal::Nanoseconds record_period_;
  hal::Nanoseconds next_record_ = 0;
  std::atomic<std::uint64_t> dropped_{0};
  ViewSnapshot scratch_{};  // the control thread's working copy (no stack frame of ~5 KiB per tick)
  std::atomic<std::int64_t> p50_{0}, p99_{0}, max_{0};
  std::atomic<std::uint64_t> runner_overruns_{0};
  std::atomic<bool> timing_known_{false};
  std::atomic<std::uint64_t> map_generation_{0};
  mutable std::mutex map_mutex_;  // non-RT only: set_map vs map(), set_coverage/set_restricted vs coverage()
  ViewMap map_;
  const CoverageMap* coverage_map_ = nullptr;  // under map_mutex_ (the tick never reads it here)
  std::vector<std::array<float, 3>> coverage_centres_, restricted_points_;
  std::vector<std::uint8_t> detached_status_;  // detach_coverage's copy
  std::uint64_t detached_changes_ = 0;
};

}  // namespace vf2::runtime
