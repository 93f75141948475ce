#pragma once
// MockDenso: the DENSO robot controller running the vf2 robot program, as seen from its RS-232C port.
// It speaks the vf2 line protocol v1.1 over any ByteStream (a MemoryBytePipe end in lockstep tests,
// the master side of a pty in real-time tests) and models what matters for the host:
//  * the line: every byte takes 10 bit times at the configured baud, in both directions (a pty or a
//    memory pipe has no baud rate of its own, so the mock paces what it reads and what it writes);
//  * the controller's response time (default 2.7 ms, thesis §4.5.2) before a frame takes effect;
//  * a joint servo: each joint moves toward the current target at its maximum speed × override;
//  * a command buffer of configurable depth, executed in order — so commands sent faster than the
//    robot can move pile up and the open-loop buffering delay of thesis §4.5.3.1 appears;
//  * controller errors ($E), e-stop, hold, and its own watchdog hold;
//  * the controller's own flange pose ($P → $C, v1.1) from a "true robot" model that may differ from the
//    host's (so commissioning tests can plant a wrong frame height or joint zero);
//  * faults: drop, delay, corrupt, truncate outgoing frames, garbage, silence, deaf input, unplug.
// step(now) advances it; events inside one step are processed at their own times, so a coarse step
// gives the same trajectory as a fine one (lockstep determinism).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "vf2/core/robot_model.hpp"
#include "vf2/hal/byte_stream.hpp"
#include "vf2/hal/clock.hpp"
#include "vf2/hal/line_protocol.hpp"
#include "vf2/hal/robot_link.hpp"
#include "vf2/mocks/wire_signal.hpp"

namespace vf2::mocks {

struct MockDensoConfig {
  std::uint32_t baud = 115'200;
  hal::Nanoseconds response_time = 2'700'000;  // thesis §4.5.2
  std::size_t buffer_depth = 64;               // queued joint targets, ≥ 1 (the executing one included)
  // Maximum joint speeds at 100 % override (rad/s). Illustrative values for a 6-axis arm of the
  // VM-6083's class, not datasheet figures; tests set their own.
  hal::ArmJoints max_speed{3.7, 3.2, 3.8, 5.2, 5.2, 7.3};
  // Joint range (rad): DESIGN §5, J1 ±170°, J2 ±100°, J3 −70…+160°, J4 ±90°, J5 ±90°, J6 ±180°.
  hal::ArmJoints min_q{-170 * kDeg, -100 * kDeg, -70 * kDeg, -90 * kDeg, -90 * kDeg, -180 * kDeg};
  hal::ArmJoints max_q{170 * kDeg, 100 * kDeg, 160 * kDeg, 90 * kDeg, 90 * kDeg, 180 * kDeg};
  hal::ArmJoints initial_q{};
  double speed_override = 1.0;            // until a $V arrives
  hal::Nanoseconds watchdog = 500'000'000;  // hold when no valid frame arrives this long (0 = off)
  // The robot as it really is, for $P (protocol v1.1): the controller computes its flange pose (tool 0,
  // base frame) from its own joint readings with this chain — its joint values are the controller's
  // readings (J7 unused) — and the pose of frame `flange_frame`. Default: the host's model.
  RobotModel true_model = thesis_vm6083_model();
  int flange_frame = 10;
  bool answers_pose_requests = true;  // false: a v1 robot program, which drops $P as an unknown frame

  static constexpr double kDeg = 3.14159265358979323846 / 180.0;
};

struct MockDensoStats {
  std::uint64_t bytes_received = 0;
  std::uint64_t frames_received = 0;  // valid
  std::uint64_t parse_errors = 0;     // any malformed line (checksum included)
  std::uint64_t checksum_errors = 0;
  std::uint64_t joint_commands = 0;
  std::uint64_t queries = 0;
  std::uint64_t holds = 0;
  std::uint64_t speed_changes = 0;
  std::uint64_t pose_requests = 0;
  std::uint64_t buffer_overwrites = 0;  // a $J replaced the newest queued target (buffer full)
  std::uint64_t rejected_targets = 0;   // outside the joint range
  std::uint64_t watchdog_holds = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_suppressed = 0;  // by drop / silence / unplug faults
  std::uint64_t requests_ignored = 0;   // by the deaf fault
};

// When a $J was seen, received and taken into the command buffer (for the cycle-time checks).
struct CommandTiming {
  std::uint32_t seq = 0;
  hal::Nanoseconds first_byte_seen = 0;  // the mock read its '$' from the stream
  hal::Nanoseconds received = 0;         // its CR finished on the (modelled) wire
  hal::Nanoseconds accepted = 0;         // received + response time: queued for the servo
};

class MockDenso {
 public:
  MockDenso(hal::ByteStream& stream, MockDensoConfig config);

  // Advances the model to `now` (monotonic, never backwards): reads the stream, handles every frame
  // and servo event due by `now` at its own time, writes whatever bytes have finished by `now`.
  void step(hal::Nanoseconds now);

  // ---- controller state, as the teach pendant would show it
  [[nodiscard]] const hal::ArmJoints& q() const { return q_; }
  [[nodiscard]] double speed_override() const { return override_; }
  [[nodiscard]] bool holding() const { return holding_; }
  [[nodiscard]] bool in_error() const { return error_code_ != 0; }
  [[nodiscard]] std::size_t queued_targets() const { return queue_count_; }
  [[nodiscard]] std::uint16_t flags() const;
  [[nodiscard]] const MockDensoStats& stats() const { return stats_; }
  [[nodiscard]] const CommandTiming& last_command() const { return last_command_; }
  [[nodiscard]] const MockDensoConfig& config() const { return cfg_; }
  // What crossed the serial wire to the robot, at the time its CR finished on the modelled wire:
  // level true = motion commanded (a `$J`), false = held (a `$H`); an off edge's previous_last is the
  // last `$J` before the `$H`. Every well-formed line counts, also one the robot program then ignores.
  [[nodiscard]] const WireSignal& wire_motion() const { return rx_motion_; }

  // ---- controller events
  // A controller error (e.g. 0x84204051 "J1 command speed limit over"): the servo stops, the buffer
  // is cleared, $E goes out, and every $S carries the error flag until clear_error().
  void inject_controller_error(std::uint32_t code);
  void clear_error();
  void set_estop(bool pressed);

  // ---- faults on the frames the mock sends
  void drop_next_replies(int n) { drop_replies_ = n; }
  void delay_next_replies(int n, hal::Nanoseconds by) { delay_replies_ = n; delay_by_ = by; }
  void corrupt_next_replies(int n) { corrupt_replies_ = n; }               // one byte altered: checksum error
  void truncate_next_replies(int n, std::size_t keep) { truncate_replies_ = n; truncate_keep_ = keep; }
  void send_garbage(std::span<const std::uint8_t> bytes);                 // raw bytes onto the line now
  void silence_until(hal::Nanoseconds t) { silent_until_ = t; }            // sends nothing, still listens
  // ---- faults on what the mock hears
  void ignore_next_requests(int n) { deaf_requests_ = n; }                 // valid frames not heard
  void unplug_until(hal::Nanoseconds t) { unplugged_until_ = t; }          // nothing in, nothing out

 private:
  struct TimedByte {
    std::uint8_t byte;
    hal::Nanoseconds done;  // when the byte has fully crossed the wire
    hal::Nanoseconds seen;  // receive path: when the mock read it from the stream
  };
  struct Event {
    hal::Nanoseconds due;
    hal::line::Frame frame;
    hal::Nanoseconds received;
    hal::Nanoseconds first_seen;
  };

  void ingest(hal::Nanoseconds now);
  void handle_line(std::span<const std::uint8_t> line, hal::Nanoseconds received, hal::Nanoseconds first_seen);
  void process_event(const Event& e);
  void advance_servo(hal::Nanoseconds until);
  void check_watchdog(hal::Nanoseconds until);
  void send_frame(const hal::line::Frame& f, hal::Nanoseconds at);
  void flush_tx(hal::Nanoseconds now);
  void stop_motion();
  [[nodiscard]] hal::line::JointsMilliDeg measured_mdeg() const;
  [[nodiscard]] bool flange_pose_wire(std::array<std::int32_t, 3>& position_um,
                                      std::array<std::int32_t, 3>& rotation_mdeg) const;
  [[nodiscard]] hal::Nanoseconds byte_time() const { return hal::line::wire_time(1, cfg_.baud); }

  hal::ByteStream& stream_;
  MockDensoConfig cfg_;
  hal::Nanoseconds now_ = 0;
  bool started_ = false;

  // receive path
  std::vector<TimedByte> rx_;  // ring
  std::size_t rx_head_ = 0, rx_count_ = 0;
  hal::Nanoseconds rx_line_free_ = 0;
  hal::line::LineAssembler assembler_;
  hal::Nanoseconds line_first_seen_ = 0;
  std::vector<Event> events_;  // ring, in due order (constant response time keeps them sorted)
  std::size_t ev_head_ = 0, ev_count_ = 0;

  // transmit path
  std::vector<TimedByte> tx_;  // ring
  std::size_t tx_head_ = 0, tx_count_ = 0;
  hal::Nanoseconds tx_line_free_ = 0;

  // servo and command buffer
  hal::ArmJoints q_{};
  hal::Nanoseconds servo_t_ = 0;
  std::vector<hal::ArmJoints> queue_;  // ring of targets, the head is being executed
  std::size_t queue_head_ = 0, queue_count_ = 0;
  double override_ = 1.0;
  bool holding_ = false;
  bool estop_ = false;
  bool buffer_full_ = false;
  std::uint32_t error_code_ = 0;
  std::uint32_t last_seq_ = 0;
  hal::Nanoseconds last_valid_rx_ = 0;
  bool heard_anything_ = false;

  // faults
  int drop_replies_ = 0, delay_replies_ = 0, corrupt_replies_ = 0, truncate_replies_ = 0, deaf_requests_ = 0;
  hal::Nanoseconds delay_by_ = 0;
  std::size_t truncate_keep_ = 0;
  hal::Nanoseconds silent_until_ = 0, unplugged_until_ = 0;

  MockDensoStats stats_;
  CommandTiming last_command_;
  WireSignal rx_motion_;
};

}  // namespace vf2::mocks
