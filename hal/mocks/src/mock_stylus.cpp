#include "vf2/mocks/mock_stylus.hpp"

#include <array>

namespace vf2::mocks {

MockStylus::MockStylus(hal::ByteStream& device_end, const MockStylusConfig& config) : stream_(device_end), cfg_(config) {
  state_.position_m = config.position_m;
  state_.orientation = config.orientation;
}

void MockStylus::step(hal::Nanoseconds now) {
  if (!stream_.is_open()) return;
  std::array<std::uint8_t, 256> buf{};
  for (int k = 0; k < 16; ++k) {  // bounded: 4 KiB per step, far more than the host sends per tick
    const hal::IoResult r = stream_.read(buf, 0);
    if (!r.ok() || r.bytes == 0) break;
    for (std::size_t i = 0; i < r.bytes; ++i) {
      if (!framer_.push(buf[i])) continue;
      if (const auto f = hal::stylus::decode_force(framer_.frame())) {
        force_ = *f;
        ++force_frames_;
      } else {
        ++bad_frames_;
      }
    }
  }
  if (silent_) {
    next_send_ = now + cfg_.period_ns;
    return;
  }
  for (int k = 0; k < 4 && now >= next_send_; ++k) {  // at most 4 frames of catch-up per step
    const auto frame = hal::stylus::encode_state(state_);
    (void)stream_.write(frame, 0);
    ++state_.seq;
    ++state_frames_;
    next_send_ += cfg_.period_ns;
  }
  if (now >= next_send_) next_send_ = now + cfg_.period_ns;  // fell behind: no burst
}

}  // namespace vf2::mocks
