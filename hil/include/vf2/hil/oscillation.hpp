#pragma once
// Sustained oscillation in a field is a violation (issue 16): the HIL scenarios (SimWorld::finish) and the
// fault / adversarial campaigns (InvariantChecker) feed this monitor the virtual robot's joint speeds of every
// tick in which a field force acts on the arm. A joint's speed reversal counts when the lobe it ends — the
// stretch of one sign — peaked above `speed_threshold`; the joint oscillates when `reversals` such reversals fall
// inside one window of `window_ticks`. The thesis's (3.54) Er in the stiff wall of Fig. 4.15 is the negative
// control (fig-4-15-kf: it must be flagged); the monitor's own specification is tests/boards_sim/test_oscillation.cpp.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "vf2/core/controller.hpp"

namespace vf2::hil {

// The thresholds, from measurements (session 5; tools/vf2hil/RELIABILITY.md, "Oscillation"): the thesis's (3.54)
// in the stiff wall of Fig. 4.15 swings J5 at ≈ 3 Hz, 21 reversals above 40 °/s in 2 s; 32 fault-campaign runs
// (16 seeds, each Er mode) reached at most 10 (the operator's fast strokes through the bridge's fields). Swings
// of 20–30 °/s at 10–30 Hz also occur in the campaign (a chatter against the sampled surfaces): below the
// threshold, not flagged.
struct OscillationParams {
  double speed_threshold = 40.0 * 3.14159265358979323846 / 180.0;  // rad/s: a lobe below it is chatter, not swing
  double sign_deadband = 1.0 * 3.14159265358979323846 / 180.0;     // rad/s: below it the sign is not decided
  std::uint32_t window_ticks = 2000;                                // 2 s at 1 kHz
  std::uint32_t reversals = 12;                                     // six full swings inside the window (≥ 3 Hz)
};

class OscillationMonitor {
 public:
  static constexpr std::size_t kJoints = 6;  // J1–J6 of the arm; J7 (the blast stream's length) is no swing of the arm
  explicit OscillationMonitor(OscillationParams p = {}) : p_(p) {}

  // One tick. `in_field`: a field force acts on the arm this tick; other ticks break no lobe but are not
  // counted (a swing in free space is the operator's).
  void step(std::uint64_t tick, const JointVec& qd, bool in_field) {
    if (!in_field) return;
    ++field_ticks_;
    for (std::size_t j = 0; j < kJoints; ++j) {
      Joint& s = joints_[j];
      const double v = qd[static_cast<int>(j)];
      if (!std::isfinite(v)) continue;
      const int sign = v > p_.sign_deadband ? 1 : v < -p_.sign_deadband ? -1 : 0;
      if (sign != 0 && s.sign != 0 && sign != s.sign) {
        // A reversal: it counts when the lobe it ends swung above the threshold.
        if (s.lobe_peak > p_.speed_threshold) push(j, tick);
        s.lobe_peak = 0.0;
      }
      if (sign != 0) s.sign = sign;
      s.lobe_peak = std::fmax(s.lobe_peak, std::fabs(v));
    }
  }

  // The most swings above the threshold of any joint inside one window, and where.
  [[nodiscard]] std::uint32_t worst_reversals() const { return worst_; }
  [[nodiscard]] int worst_joint() const { return worst_joint_; }            // 0-based, -1: none
  [[nodiscard]] std::uint64_t worst_tick() const { return worst_tick_; }    // the window's last reversal
  [[nodiscard]] bool oscillating() const { return worst_ >= p_.reversals; }
  [[nodiscard]] std::uint64_t first_tick() const { return first_tick_; }    // when it first reached `reversals`
  [[nodiscard]] std::uint64_t field_ticks() const { return field_ticks_; }  // ticks with a field force
  [[nodiscard]] const OscillationParams& params() const { return p_; }

 private:
  static constexpr std::size_t kRing = 64;  // more reversals than any window can need to hold
  struct Joint {
    int sign = 0;
    double lobe_peak = 0.0;
    std::array<std::uint64_t, kRing> at{};  // ticks of the last reversals (ring)
    std::size_t count = 0;                  // reversals pushed so far
  };
  void push(std::size_t j, std::uint64_t tick) {
    Joint& s = joints_[j];
    s.at[s.count % kRing] = tick;
    ++s.count;
    // Reversals inside the window that ends here (bounded by the ring).
    std::uint32_t n = 0;
    for (std::size_t k = 0; k < kRing && k < s.count; ++k) {
      const std::uint64_t t = s.at[(s.count - 1 - k) % kRing];
      if (tick - t >= p_.window_ticks) break;
      ++n;
    }
    if (n > worst_) {
      worst_ = n;
      worst_joint_ = static_cast<int>(j);
      worst_tick_ = tick;
    }
    if (n >= p_.reversals && first_tick_ == 0) first_tick_ = tick;
  }

  OscillationParams p_;
  std::array<Joint, kJoints> joints_{};
  std::uint32_t worst_ = 0;
  int worst_joint_ = -1;
  std::uint64_t worst_tick_ = 0, first_tick_ = 0, field_ticks_ = 0;
};

// "sustained oscillation in a field: J2 reversed its speed 9 times within 1.0 s …" (a failure's words).
[[nodiscard]] std::string oscillation_text(const OscillationMonitor& m);

}  // namespace vf2::hil
