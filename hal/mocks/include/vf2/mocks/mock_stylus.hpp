#pragma once
// MockStylus: a simulated 6-DOF stylus (position + orientation, 3-DOF force: a Phantom-Omni-class
// device behind a serial bridge) on the device end of a byte stream, speaking the protocol of
// STYLUS_PROTOCOL.md (beside this folder): it sends its state every `period_ns` and takes the host's
// force frames. Its pose and buttons are set by a script or a simulated operator. No allocation in step().
#include <cstdint>

#include "vf2/hal/byte_stream.hpp"
#include "vf2/hal/clock.hpp"
#include "vf2/hal/stylus_protocol.hpp"

namespace vf2::mocks {

struct MockStylusConfig {
  hal::Nanoseconds period_ns = hal::kNsPerMs;  // state frames at 1 kHz
  Vec3 position_m = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

class MockStylus {
 public:
  MockStylus(hal::ByteStream& device_end, const MockStylusConfig& config);

  // Reads the host's force frames and sends every state frame due by `now`.
  void step(hal::Nanoseconds now);

  void set_pose(const Vec3& position_m, const Eigen::Quaterniond& orientation) {
    state_.position_m = position_m;
    state_.orientation = orientation;
  }
  void set_buttons(std::uint8_t bits) { state_.buttons = bits; }
  void set_silent(bool silent) { silent_ = silent; }  // fault: stops sending (unplugged bridge)

  [[nodiscard]] const Vec3& position() const { return state_.position_m; }
  [[nodiscard]] const Eigen::Quaterniond& orientation() const { return state_.orientation; }
  [[nodiscard]] const Vec3& force() const { return force_; }  // the last valid force frame, N
  [[nodiscard]] std::uint64_t force_frames() const { return force_frames_; }
  [[nodiscard]] std::uint64_t bad_frames() const { return bad_frames_; }
  [[nodiscard]] std::uint64_t state_frames() const { return state_frames_; }

 private:
  hal::ByteStream& stream_;
  MockStylusConfig cfg_;
  hal::stylus::StylusState state_{};
  hal::stylus::Framer<hal::stylus::kForceBytes> framer_{hal::stylus::kForceType};
  Vec3 force_ = Vec3::Zero();
  hal::Nanoseconds next_send_ = 0;
  bool silent_ = false;
  std::uint64_t force_frames_ = 0, bad_frames_ = 0, state_frames_ = 0;
};

}  // namespace vf2::mocks
