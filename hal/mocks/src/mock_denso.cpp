// MockDenso — see mock_denso.hpp for what it models and why.
#include "vf2/mocks/mock_denso.hpp"

#include "vf2/core/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace vf2::mocks {

namespace line = hal::line;
using hal::Nanoseconds;

namespace {
constexpr std::size_t kRxCapacity = 8192;
constexpr std::size_t kTxCapacity = 8192;
constexpr std::size_t kEventCapacity = 1024;
constexpr std::size_t kMaxBufferDepth = 1 << 16;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr double kNsToS = 1e-9;
}  // namespace

MockDenso::MockDenso(hal::ByteStream& stream, MockDensoConfig config)
    : stream_(stream), cfg_(config), rx_(kRxCapacity), events_(kEventCapacity), tx_(kTxCapacity) {
  cfg_.buffer_depth = std::clamp<std::size_t>(cfg_.buffer_depth, 1, kMaxBufferDepth);
  queue_.resize(cfg_.buffer_depth);
  q_ = cfg_.initial_q;
  override_ = std::clamp(cfg_.speed_override, 0.01, 1.0);
}

std::uint16_t MockDenso::flags() const {
  std::uint16_t f = 0;
  if (!estop_) f |= line::flag::kServoOn;
  if (estop_) f |= line::flag::kEStop;
  if (queue_count_ > 0 && !holding_ && error_code_ == 0 && !estop_) f |= line::flag::kMoving;
  if (error_code_ != 0) f |= line::flag::kError;
  if (holding_) f |= line::flag::kHolding;
  if (buffer_full_) f |= line::flag::kBufferFull;
  return f;
}

void MockDenso::step(Nanoseconds now) {
  if (!started_) {
    started_ = true;
    now_ = servo_t_ = rx_line_free_ = tx_line_free_ = last_valid_rx_ = now;
  }
  now = std::max(now, now_);
  ingest(now);

  // Handle received bytes and due events in time order, the servo advanced to each one's time.
  // The watchdog's deadline is an event too, so it trips at its own time whatever the step.
  for (;;) {
    const Nanoseconds t_rx = rx_count_ > 0 ? rx_[rx_head_].done : INT64_MAX;
    const Nanoseconds t_ev = ev_count_ > 0 ? events_[ev_head_].due : INT64_MAX;
    const bool wd_armed = cfg_.watchdog > 0 && heard_anything_ && !holding_;
    const Nanoseconds t_wd = wd_armed ? last_valid_rx_ + cfg_.watchdog + 1 : INT64_MAX;
    const Nanoseconds t = std::min({t_rx, t_ev, t_wd});
    if (t > now) break;
    advance_servo(t);
    check_watchdog(t);
    now_ = t;
    if (t == t_wd && t < t_rx && t < t_ev) continue;  // only the watchdog was due
    if (t_ev <= t_rx) {
      const Event e = events_[ev_head_];
      ev_head_ = (ev_head_ + 1) % events_.size();
      --ev_count_;
      process_event(e);
    } else {
      const TimedByte b = rx_[rx_head_];
      rx_head_ = (rx_head_ + 1) % rx_.size();
      --rx_count_;
      if (b.byte == '$') line_first_seen_ = b.seen;
      if (assembler_.push(b.byte)) handle_line(assembler_.line(), b.done, line_first_seen_);
    }
  }
  advance_servo(now);
  check_watchdog(now);
  now_ = now;
  flush_tx(now);
}

void MockDenso::ingest(Nanoseconds now) {
  std::array<std::uint8_t, 256> buf{};
  const bool unplugged = now < unplugged_until_;
  for (int guard = 0; guard < 64; ++guard) {  // bounded: at most 16 KiB per step
    const hal::IoResult r = stream_.read(buf, 0);
    if (!r.ok() || r.bytes == 0) break;
    if (unplugged) continue;  // the cable is out: the bytes never arrive
    stats_.bytes_received += r.bytes;
    for (std::size_t i = 0; i < r.bytes; ++i) {
      if (rx_count_ == rx_.size()) break;  // receive buffer overrun: the byte is lost
      // The byte starts on the wire when the line is free (not before it was seen) and takes 10 bit times.
      const Nanoseconds done = std::max(rx_line_free_, now) + byte_time();
      rx_line_free_ = done;
      rx_[(rx_head_ + rx_count_) % rx_.size()] = TimedByte{buf[i], done, now};
      ++rx_count_;
    }
  }
}

void MockDenso::handle_line(std::span<const std::uint8_t> bytes, Nanoseconds received, Nanoseconds first_seen) {
  const line::ParseResult r = line::parse_frame(bytes);
  if (!r.ok()) {
    ++stats_.parse_errors;
    if (r.error == line::ParseError::BadChecksum) ++stats_.checksum_errors;
    return;  // the robot program ignores a malformed line (the host times out and retries)
  }
  if (r.frame.type == line::FrameType::PoseRequest && !cfg_.answers_pose_requests) {
    ++stats_.parse_errors;  // a v1 robot program: 'P' is an unknown type, the line is dropped
    return;
  }
  if (r.frame.type == line::FrameType::Joint) rx_motion_.observe(true, received);
  if (r.frame.type == line::FrameType::Hold) rx_motion_.observe(false, received);
  if (deaf_requests_ > 0) {
    --deaf_requests_;
    ++stats_.requests_ignored;
    return;
  }
  ++stats_.frames_received;
  last_valid_rx_ = received;
  heard_anything_ = true;
  if (ev_count_ == events_.size()) return;  // cannot happen at any sane rate; dropped
  // Constant response time keeps events in receive order, i.e. sorted by due time.
  events_[(ev_head_ + ev_count_) % events_.size()] = Event{received + cfg_.response_time, r.frame, received, first_seen};
  ++ev_count_;
}

void MockDenso::process_event(const Event& e) {
  const line::Frame& f = e.frame;
  switch (f.type) {
    case line::FrameType::Joint: {
      ++stats_.joint_commands;
      last_seq_ = f.seq;
      if (error_code_ != 0 || estop_) return;  // ignored until the error is cleared
      hal::ArmJoints target{};
      bool in_range = true;
      for (std::size_t j = 0; j < hal::kArmJoints; ++j) {
        target[j] = line::mdeg_to_degrees(f.joints_mdeg[j]) * kDegToRad;
        in_range = in_range && target[j] >= cfg_.min_q[j] - 1e-9 && target[j] <= cfg_.max_q[j] + 1e-9;
      }
      if (!in_range) {
        ++stats_.rejected_targets;
        line::Frame err{};
        err.type = line::FrameType::Error;
        err.seq = f.seq;
        err.code = line::robot_code::kTargetOutOfRange;
        send_frame(err, e.due);
        return;
      }
      holding_ = false;
      if (queue_count_ == queue_.size()) {
        // Full: the newest target replaces the newest queued one, so the robot still ends where the
        // host wants it; the flag tells the host it is sending faster than the robot moves.
        queue_[(queue_head_ + queue_count_ - 1) % queue_.size()] = target;
        ++stats_.buffer_overwrites;
        buffer_full_ = true;
      } else {
        queue_[(queue_head_ + queue_count_) % queue_.size()] = target;
        ++queue_count_;
        buffer_full_ = false;  // the flag reports the last $J, as the robot program does
      }
      last_command_ = CommandTiming{f.seq, e.first_seen, e.received, e.due};
      return;
    }
    case line::FrameType::Query: {
      ++stats_.queries;
      line::Frame s{};
      s.type = line::FrameType::State;
      s.seq = f.seq;
      s.joints_mdeg = measured_mdeg();
      s.flags = flags();
      send_frame(s, e.due);
      return;
    }
    case line::FrameType::Hold: {
      ++stats_.holds;
      holding_ = true;
      stop_motion();
      line::Frame a{};
      a.type = line::FrameType::Ack;
      a.seq = f.seq;
      send_frame(a, e.due);
      return;
    }
    case line::FrameType::Speed: {
      ++stats_.speed_changes;
      override_ = static_cast<double>(f.speed_percent) / 100.0;
      line::Frame a{};
      a.type = line::FrameType::Ack;
      a.seq = f.seq;
      send_frame(a, e.due);
      return;
    }
    case line::FrameType::PoseRequest: {
      ++stats_.pose_requests;
      line::Frame c{};
      c.type = line::FrameType::Pose;
      c.seq = f.seq;
      if (!flange_pose_wire(c.position_um, c.rotation_mdeg)) return;  // a pose the wire cannot carry: no reply
      send_frame(c, e.due);
      return;
    }
    case line::FrameType::State:
    case line::FrameType::Error:
    case line::FrameType::Ack:
    case line::FrameType::Pose:
      return;  // robot → host types: a robot never acts on them
  }
}

bool MockDenso::flange_pose_wire(std::array<std::int32_t, 3>& position_um, std::array<std::int32_t, 3>& rotation_mdeg) const {
  // The controller's pose is computed from its own (wire-resolution) joint readings, as CURPOS is.
  const line::JointsMilliDeg reading = measured_mdeg();
  JointVec q = JointVec::Zero();
  for (std::size_t j = 0; j < hal::kArmJoints; ++j)
    q[static_cast<Eigen::Index>(j)] = line::mdeg_to_degrees(reading[j]) * kDegToRad;
  RobotModel chain = cfg_.true_model;
  chain.base = Pose{};  // the controller's base frame, not the platform's world pose
  FrameSet fk;
  if (forward_kinematics(chain, q, fk) != Status::Ok || cfg_.flange_frame < 0 || cfg_.flange_frame > fk.count)
    return false;
  return line::pose_to_wire(fk[cfg_.flange_frame], position_um, rotation_mdeg);
}

void MockDenso::advance_servo(Nanoseconds until) {
  if (until <= servo_t_) return;
  double remaining = static_cast<double>(until - servo_t_) * kNsToS;
  servo_t_ = until;
  if (holding_ || error_code_ != 0 || estop_) return;
  // Bounded: every full iteration pops one target.
  while (remaining > 0.0 && queue_count_ > 0) {
    const hal::ArmJoints& target = queue_[queue_head_];
    double t_needed = 0.0;  // the slowest joint decides when the move is complete
    for (std::size_t j = 0; j < hal::kArmJoints; ++j)
      t_needed = std::max(t_needed, std::abs(target[j] - q_[j]) / (cfg_.max_speed[j] * override_));
    if (t_needed <= remaining) {
      q_ = target;
      remaining -= t_needed;
      queue_head_ = (queue_head_ + 1) % queue_.size();
      --queue_count_;
    } else {
      for (std::size_t j = 0; j < hal::kArmJoints; ++j) {
        const double err = target[j] - q_[j];
        const double max_step = cfg_.max_speed[j] * override_ * remaining;
        q_[j] += std::clamp(err, -max_step, max_step);
      }
      remaining = 0.0;
    }
  }
}

void MockDenso::check_watchdog(Nanoseconds t) {
  if (cfg_.watchdog <= 0 || !heard_anything_ || holding_) return;
  if (t - last_valid_rx_ <= cfg_.watchdog) return;
  holding_ = true;
  stop_motion();
  ++stats_.watchdog_holds;
  line::Frame err{};
  err.type = line::FrameType::Error;
  err.seq = last_seq_;
  err.code = line::robot_code::kWatchdogHold;
  send_frame(err, t);
}

void MockDenso::stop_motion() {
  queue_head_ = 0;
  queue_count_ = 0;
  buffer_full_ = false;
}

line::JointsMilliDeg MockDenso::measured_mdeg() const {
  line::JointsMilliDeg out{};
  for (std::size_t j = 0; j < hal::kArmJoints; ++j) {
    std::int32_t v = 0;
    (void)line::degrees_to_mdeg(q_[j] * kRadToDeg, v);  // q stays inside ±180°: always representable
    out[j] = v;
  }
  return out;
}

void MockDenso::send_frame(const line::Frame& f, Nanoseconds at) {
  if (at < unplugged_until_ || at < silent_until_) {
    ++stats_.frames_suppressed;
    return;
  }
  if (drop_replies_ > 0) {
    --drop_replies_;
    ++stats_.frames_suppressed;
    return;
  }
  line::FrameBuffer buf{};
  std::size_t n = line::format_frame(buf, f);
  if (n == 0) return;
  if (corrupt_replies_ > 0) {
    --corrupt_replies_;
    buf[4] = static_cast<std::uint8_t>(buf[4] ^ 0x01);  // a sequence digit changes: only the checksum tells
  }
  if (truncate_replies_ > 0) {
    --truncate_replies_;
    n = std::min(n, truncate_keep_);
  }
  Nanoseconds start = at;
  if (delay_replies_ > 0) {
    --delay_replies_;
    start += delay_by_;
  }
  for (std::size_t i = 0; i < n && tx_count_ < tx_.size(); ++i) {
    const Nanoseconds done = std::max(tx_line_free_, start) + byte_time();
    tx_line_free_ = done;
    tx_[(tx_head_ + tx_count_) % tx_.size()] = TimedByte{buf[i], done, at};
    ++tx_count_;
  }
  ++stats_.frames_sent;
}

void MockDenso::send_garbage(std::span<const std::uint8_t> bytes) {
  if (now_ < unplugged_until_) return;
  for (std::size_t i = 0; i < bytes.size() && tx_count_ < tx_.size(); ++i) {
    const Nanoseconds done = std::max(tx_line_free_, now_) + byte_time();
    tx_line_free_ = done;
    tx_[(tx_head_ + tx_count_) % tx_.size()] = TimedByte{bytes[i], done, now_};
    ++tx_count_;
  }
}

void MockDenso::flush_tx(Nanoseconds now) {
  std::array<std::uint8_t, 256> buf{};
  const bool unplugged = now < unplugged_until_;
  for (int guard = 0; guard < 64; ++guard) {
    std::size_t n = 0;
    while (n < buf.size() && n < tx_count_ && tx_[(tx_head_ + n) % tx_.size()].done <= now) {
      buf[n] = tx_[(tx_head_ + n) % tx_.size()].byte;
      ++n;
    }
    if (n == 0) return;
    std::size_t written = n;
    if (!unplugged) {
      const hal::IoResult r = stream_.write(std::span<const std::uint8_t>(buf.data(), n), 0);
      written = r.ok() ? r.bytes : n;  // a dead stream loses the bytes, like a dead line
    }
    tx_head_ = (tx_head_ + written) % tx_.size();
    tx_count_ -= written;
    if (written < n) return;  // the stream is full: the rest goes out next step (late)
  }
}

void MockDenso::inject_controller_error(std::uint32_t code) {
  error_code_ = code;
  stop_motion();
  line::Frame err{};
  err.type = line::FrameType::Error;
  err.seq = last_seq_;
  err.code = code;
  send_frame(err, now_);
}

void MockDenso::clear_error() { error_code_ = 0; }

void MockDenso::set_estop(bool pressed) {
  estop_ = pressed;
  if (pressed) stop_motion();
}

}  // namespace vf2::mocks
