// DensoLink — see denso_link.hpp.
#include "vf2/drivers/denso/denso_link.hpp"
#include "vf2/core/mutation.hpp"

#include <algorithm>
#include <cmath>

namespace vf2::drivers::denso {

namespace line = hal::line;
using hal::Nanoseconds;

namespace {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
Nanoseconds seconds_to_ns(double s) { return static_cast<Nanoseconds>(std::llround(s * 1e9)); }

hal::RobotStatus decode(std::uint16_t flags) {
  hal::RobotStatus st;
  st.servo_on = (flags & line::flag::kServoOn) != 0;
  st.estop = (flags & line::flag::kEStop) != 0;
  st.moving = (flags & line::flag::kMoving) != 0;
  st.error = (flags & line::flag::kError) != 0;
  st.holding = (flags & line::flag::kHolding) != 0;
  st.buffer_full = (flags & line::flag::kBufferFull) != 0;
  return st;
}
}  // namespace

DensoLink::DensoLink(hal::ByteStream& stream, const config::RobotLinkConfig& config)
    : stream_(stream),
      cfg_(config),
      period_(seconds_to_ns(config.period_s)),
      reply_timeout_(seconds_to_ns(config::effective_reply_timeout_s(config))),
      silence_timeout_(seconds_to_ns(config.silence_timeout_s)),
      heartbeat_(seconds_to_ns(config.heartbeat_period_s)),
      reconnect_interval_(seconds_to_ns(config.reconnect_interval_s)),
      speed_percent_(std::clamp(static_cast<int>(std::lround(config.speed_override * 100.0)), 1, 100)) {}

Nanoseconds DensoLink::expected_cycle() const {
  const Nanoseconds response = seconds_to_ns(cfg_.response_time_s);
  return cfg_.mode == config::RobotLinkMode::ClosedLoop ? line::closed_loop_exchange_time(cfg_.baud, response)
                                                        : line::open_loop_command_time(cfg_.baud, response);
}

bool DensoLink::supervised() const {
  return cfg_.mode == config::RobotLinkMode::ClosedLoop || heartbeat_ > 0;
}

std::uint32_t DensoLink::take_seq() {
  const std::uint32_t s = seq_;
  seq_ = line::next_seq(seq_);
  return s;
}

void DensoLink::reset_exchange_state(Nanoseconds now) {
  awaiting_ = false;
  tx_len_ = tx_pos_ = 0;
  assembler_.reset();
  next_cycle_at_ = now;
  next_heartbeat_at_ = now;
  last_valid_rx_at_ = now;  // the silence window starts when the line does
  speed_pending_ = true;    // a (re)connected robot gets the override again
}

hal::LinkResult DensoLink::activate(Nanoseconds now) {
  if (active_) return hal::LinkResult::Ok;
  if (stream_.open() != hal::StreamError::Ok) return hal::LinkResult::OpenFailed;
  stream_.discard_input();
  active_ = connected_ = true;
  holding_ = hold_pending_ = false;
  robot_error_active_ = robot_estop_ = false;
  last_robot_error_ = 0;
  seq_ = 1;
  counters_ = {};
  feedback_ = {};
  assembler_dropped_seen_ = 0;
  assembler_ = {};
  reset_exchange_state(now);
  return hal::LinkResult::Ok;
}

void DensoLink::deactivate(Nanoseconds /*now*/) {
  if (!active_) return;
  if (connected_) {
    // Best effort: tell the robot to hold before the line goes quiet (its watchdog holds anyway).
    line::FrameBuffer buf{};
    const std::size_t n = line::format_hold(buf, take_seq());
    (void)stream_.write(std::span<const std::uint8_t>(buf.data(), n), 20 * hal::kNsPerMs);
    stream_.close();
  }
  active_ = connected_ = false;
}

hal::LinkResult DensoLink::set_target(const hal::ArmJoints& q) {
  line::JointsMilliDeg mdeg{};
  for (std::size_t j = 0; j < hal::kArmJoints; ++j) {
    if (!std::isfinite(q[j])) return hal::LinkResult::InvalidArgument;
    if (!line::degrees_to_mdeg(config::controller_joint(cfg_, j, q[j]) * kRadToDeg, mdeg[j]))
      return hal::LinkResult::OutOfRange;
  }
  target_mdeg_ = mdeg;
  has_target_ = true;
  return hal::LinkResult::Ok;
}

hal::LinkResult DensoLink::set_speed_override(double fraction) {
  if (!std::isfinite(fraction) || fraction <= 0.0 || fraction > 1.0) return hal::LinkResult::InvalidArgument;
  speed_percent_ = std::clamp(static_cast<int>(std::lround(fraction * 100.0)), 1, 100);
  speed_pending_ = true;
  return hal::LinkResult::Ok;
}

void DensoLink::hold(Nanoseconds /*now*/) {
  holding_ = true;
  hold_pending_ = true;
}

void DensoLink::resume(Nanoseconds /*now*/) {
  holding_ = false;
  hold_pending_ = false;
}

hal::LinkHealth DensoLink::health(Nanoseconds now) const {
  if (!active_) return hal::LinkHealth::Inactive;
  if (!connected_) return hal::LinkHealth::Disconnected;
  if (supervised() && now - last_valid_rx_at_ > silence_timeout_ * (VF2_MUTANT(25) ? 2 : 1)) return hal::LinkHealth::Silent;
  if (robot_error_active_ || robot_estop_) return hal::LinkHealth::RobotError;
  return hal::LinkHealth::Healthy;
}

void DensoLink::lose_stream(Nanoseconds now) {
  ++counters_.disconnects;
  stream_.close();
  connected_ = false;
  awaiting_ = false;
  tx_len_ = tx_pos_ = 0;
  holding_ = true;  // latched: the runtime resumes after re-seating on fresh measured joints
  hold_pending_ = true;
  next_reconnect_at_ = now + reconnect_interval_;
}

void DensoLink::poll(Nanoseconds now) {
  if (!active_) return;
  if (!connected_) {
    if (now < next_reconnect_at_) return;
    if (stream_.open() != hal::StreamError::Ok) {
      next_reconnect_at_ = now + reconnect_interval_;
      return;
    }
    ++counters_.reconnects;
    connected_ = true;
    stream_.discard_input();
    reset_exchange_state(now);
  }

  receive(now);
  if (!connected_) return;

  if (awaiting_ && now >= deadline_) {  // the $S for awaiting_seq_ is lost
    ++counters_.reply_timeouts;
    awaiting_ = false;
  }
  if (supervised() && now - last_valid_rx_at_ > silence_timeout_ && !holding_) {
    holding_ = true;  // a silent link holds the robot; latched until resume()
    hold_pending_ = true;
  }
  transmit(now);
}

void DensoLink::receive(Nanoseconds now) {
  std::array<std::uint8_t, 256> buf{};
  for (int guard = 0; guard < 16; ++guard) {  // bounded: 4 KiB per poll, far above any baud's rate
    const hal::IoResult r = stream_.read(buf, 0);
    if (!r.ok()) {
      lose_stream(now);
      return;
    }
    if (r.bytes == 0) break;
    counters_.bytes_received += r.bytes;
    for (std::size_t i = 0; i < r.bytes; ++i)
      if (assembler_.push(buf[i])) handle_line(assembler_.line(), now);
    if (r.bytes < buf.size()) break;
  }
  // Lines the assembler threw away (a '$' inside a line: truncated; overlong) and stray bytes.
  counters_.malformed_frames += assembler_.dropped_lines() - assembler_dropped_seen_;
  assembler_dropped_seen_ = assembler_.dropped_lines();
  counters_.garbage_bytes = assembler_.garbage_bytes();
}

void DensoLink::handle_line(std::span<const std::uint8_t> bytes, Nanoseconds now) {
  const line::ParseResult r = line::parse_frame(bytes);
  if (!r.ok()) {
    if (r.error == line::ParseError::BadChecksum) ++counters_.checksum_errors;
    else ++counters_.malformed_frames;
    return;
  }
  ++counters_.frames_received;
  last_valid_rx_at_ = now;
  const line::Frame& f = r.frame;
  switch (f.type) {
    case line::FrameType::State: {
      if (awaiting_ && f.seq == awaiting_seq_) {
        awaiting_ = false;
        for (std::size_t j = 0; j < hal::kArmJoints; ++j)
          feedback_.q[j] = config::model_joint(cfg_, j, line::mdeg_to_degrees(f.joints_mdeg[j]) * kDegToRad);
        feedback_.status = decode(f.flags);
        feedback_.received_at = now;
        feedback_.cycle_time = now - sent_at_;
        feedback_.seq = f.seq;
        ++feedback_.count;
        robot_error_active_ = feedback_.status.error;
        robot_estop_ = feedback_.status.estop;
      } else if (!awaiting_ || line::seq_older(f.seq, awaiting_seq_)) {
        ++counters_.stale_replies;  // answers a request that already timed out: too old to use
      } else {
        ++counters_.unexpected_frames;  // a sequence we never sent
      }
      return;
    }
    case line::FrameType::Error:
      ++counters_.robot_errors;
      last_robot_error_ = f.code;
      // A watchdog hold or a refused target is reported but is not a controller fault.
      if (f.code != line::robot_code::kWatchdogHold && f.code != line::robot_code::kTargetOutOfRange)
        robot_error_active_ = !VF2_MUTANT(24);
      return;
    case line::FrameType::Ack:
      return;
    case line::FrameType::Joint:
    case line::FrameType::Query:
    case line::FrameType::Hold:
    case line::FrameType::Speed:
    case line::FrameType::PoseRequest:
      ++counters_.unexpected_frames;  // host → robot types coming back: a loopback or a crossed cable
      return;
    case line::FrameType::Pose:
      ++counters_.unexpected_frames;  // the real-time link never asks for the pose (vf2ctl robot does)
      return;
  }
}

bool DensoLink::append_frame(std::size_t n) {
  if (n == 0) return false;
  tx_len_ += n;
  ++counters_.frames_sent;
  return true;
}

void DensoLink::transmit(Nanoseconds now) {
  const bool cycle_due = now >= next_cycle_at_;
  if (tx_pos_ < tx_len_) {
    // Still writing the previous frames: the line is slower than the period asks.
    if (cycle_due && cfg_.mode == config::RobotLinkMode::OpenLoop) {
      ++counters_.send_overruns;
      next_cycle_at_ = now + period_;
    }
  } else {
    tx_len_ = tx_pos_ = 0;
    auto room = [&]() { return std::span<std::uint8_t>(tx_.data() + tx_len_, tx_.size() - tx_len_); };
    if (hold_pending_) {
      hold_pending_ = !append_frame(line::format_hold(room(), take_seq()));
    }
    if (speed_pending_) {
      speed_pending_ = !append_frame(line::format_speed(room(), take_seq(), speed_percent_));
    }
    if (cfg_.mode == config::RobotLinkMode::ClosedLoop) {
      if (cycle_due && !awaiting_) {
        // $J (unless holding or no target yet), then $Q: the $S that answers it is this cycle's feedback.
        if (!holding_ && has_target_) (void)append_frame(line::format_joint(room(), take_seq(), target_mdeg_));
        awaiting_seq_ = take_seq();
        if (append_frame(line::format_query(room(), awaiting_seq_))) {
          awaiting_ = true;
          sent_at_ = now;
          deadline_ = now + reply_timeout_;
        }
        next_cycle_at_ = now + period_;
      }
    } else {
      if (cycle_due) {
        if (!holding_ && has_target_) (void)append_frame(line::format_joint(room(), take_seq(), target_mdeg_));
        // Keep the period's phase; after a stall, restart it from now rather than bursting.
        next_cycle_at_ = (now - next_cycle_at_ < period_) ? next_cycle_at_ + period_ : now + period_;
      }
      if (heartbeat_ > 0 && now >= next_heartbeat_at_ && !awaiting_) {
        awaiting_seq_ = take_seq();
        if (append_frame(line::format_query(room(), awaiting_seq_))) {
          awaiting_ = true;
          sent_at_ = now;
          deadline_ = now + reply_timeout_;
        }
        next_heartbeat_at_ = now + heartbeat_;
      }
    }
  }
  if (tx_pos_ < tx_len_) {
    const hal::IoResult w =
        stream_.write(std::span<const std::uint8_t>(tx_.data() + tx_pos_, tx_len_ - tx_pos_), 0);
    if (!w.ok()) {
      lose_stream(now);
      return;
    }
    tx_pos_ += w.bytes;
    counters_.bytes_sent += w.bytes;
  }
}

}  // namespace vf2::drivers::denso
