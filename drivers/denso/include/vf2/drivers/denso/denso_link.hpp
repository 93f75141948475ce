#pragma once
// DensoLink: hal::RobotLink for a DENSO controller running the vf2 robot program (drivers/denso/pac),
// over any hal::ByteStream, speaking the vf2 line protocol v1 (drivers/denso/PROTOCOL.md).
//
// Open loop (thesis §4.5.3.1): a $J with the newest target every period; a $Q every heartbeat period
// only to supervise the link. Closed loop (§4.5.3.2): $J + $Q back to back, then wait for the $S that
// answers that $Q (reply timeout derived from the wire time at the baud plus the response time); its
// joints are handed to the runtime, which re-seats the virtual robot on them.
// Never blocks: poll(now) reads what has arrived, checks deadlines and writes what is due.
#include <array>
#include <cstdint>

#include "vf2/config/robot_link_config.hpp"
#include "vf2/hal/byte_stream.hpp"
#include "vf2/hal/line_protocol.hpp"
#include "vf2/hal/robot_link.hpp"

namespace vf2::drivers::denso {

class DensoLink final : public hal::RobotLink {
 public:
  DensoLink(hal::ByteStream& stream, const config::RobotLinkConfig& config);

  hal::LinkResult activate(hal::Nanoseconds now) override;
  void deactivate(hal::Nanoseconds now) override;
  [[nodiscard]] bool active() const override { return active_; }
  hal::LinkResult set_target(const hal::ArmJoints& q) override;
  void poll(hal::Nanoseconds now) override;
  void hold(hal::Nanoseconds now) override;
  void resume(hal::Nanoseconds now) override;
  [[nodiscard]] bool holding() const override { return holding_; }
  hal::LinkResult set_speed_override(double fraction) override;
  [[nodiscard]] hal::LinkHealth health(hal::Nanoseconds now) const override;
  [[nodiscard]] const hal::RobotFeedback& feedback() const override { return feedback_; }
  [[nodiscard]] const hal::RobotLinkCounters& counters() const override { return counters_; }
  [[nodiscard]] std::uint32_t last_robot_error() const override { return last_robot_error_; }

  // Timing derived from the configuration.
  [[nodiscard]] hal::Nanoseconds reply_timeout() const { return reply_timeout_; }
  // Wire time + response time of one exchange (closed loop) or one command (open loop).
  [[nodiscard]] hal::Nanoseconds expected_cycle() const;
  [[nodiscard]] const config::RobotLinkConfig& config() const { return cfg_; }

 private:
  void reset_exchange_state(hal::Nanoseconds now);
  void receive(hal::Nanoseconds now);
  void handle_line(std::span<const std::uint8_t> bytes, hal::Nanoseconds now);
  void transmit(hal::Nanoseconds now);
  void lose_stream(hal::Nanoseconds now);
  bool append_frame(std::size_t n);  // the frame formatted at tx_[tx_len_]; false when it did not fit
  [[nodiscard]] bool supervised() const;
  [[nodiscard]] std::uint32_t take_seq();

  hal::ByteStream& stream_;
  config::RobotLinkConfig cfg_;
  hal::Nanoseconds period_;
  hal::Nanoseconds reply_timeout_;
  hal::Nanoseconds silence_timeout_;
  hal::Nanoseconds heartbeat_;
  hal::Nanoseconds reconnect_interval_;

  bool active_ = false;
  bool connected_ = false;
  bool holding_ = false;
  bool hold_pending_ = false;
  bool speed_pending_ = false;
  int speed_percent_ = 25;

  hal::line::JointsMilliDeg target_mdeg_{};
  bool has_target_ = false;

  std::uint32_t seq_ = 0;
  bool awaiting_ = false;
  std::uint32_t awaiting_seq_ = 0;
  hal::Nanoseconds sent_at_ = 0;
  hal::Nanoseconds deadline_ = 0;
  hal::Nanoseconds next_cycle_at_ = 0;
  hal::Nanoseconds next_heartbeat_at_ = 0;
  hal::Nanoseconds last_valid_rx_at_ = 0;
  hal::Nanoseconds next_reconnect_at_ = 0;

  std::array<std::uint8_t, 4 * hal::line::kMaxFrameBytes> tx_{};
  std::size_t tx_len_ = 0;
  std::size_t tx_pos_ = 0;

  hal::line::LineAssembler assembler_;
  std::uint64_t assembler_dropped_seen_ = 0;

  bool robot_error_active_ = false;
  bool robot_estop_ = false;
  std::uint32_t last_robot_error_ = 0;
  hal::RobotFeedback feedback_{};
  hal::RobotLinkCounters counters_{};
};

}  // namespace vf2::drivers::denso
