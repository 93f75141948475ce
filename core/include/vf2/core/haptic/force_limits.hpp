#pragma once
// Device force limits and stability checks: the last stage before a force reaches the operator's hand.
//
//  * per-axis capacity of the device (Falcon defaults from Fig. 5.10: 0.7 kgf on X and Y, 1.8 kgf on Z),
//    enforced by a smooth soft limit that scales the whole vector (its direction is kept);
//  * a force-rate limit (‖Δf‖ ≤ rate·dt per tick);
//  * a guard on the device sample: a non-finite position or a jump larger than the device can move in
//    one tick gives zero force and a fault for the supervisor (never a spike);
//  * the sampled-system passivity bound b > K·T/2 (Colgate & Schenkel) for the configured stiffness.
// All forces here are in the device's own frame, newtons.
#include <cstdint>

#include "vf2/core/types.hpp"

namespace vf2::haptic {

enum class ForceFault : std::uint8_t {
  None = 0,
  NonFiniteInput,  // the device position, the requested force or dt was NaN/Inf (or dt ≤ 0)
  PositionJump,    // the device moved further in one tick than it physically can
  Recovering,      // first good sample after a fault: the reference is re-seated, force still zero
};
[[nodiscard]] constexpr const char* to_string(ForceFault f) {
  switch (f) {
    case ForceFault::None: return "none";
    case ForceFault::NonFiniteInput: return "non-finite input";
    case ForceFault::PositionJump: return "position jump";
    case ForceFault::Recovering: return "recovering";
  }
  return "unknown";
}

struct ForceLimitParams {
  // Per-axis capacity in the device frame, N (Fig. 5.10: 0.7, 0.7, 1.8 kgf).
  Vec3 capacity_N{0.7 * kKgfToN, 0.7 * kKgfToN, 1.8 * kKgfToN};
  // Fraction of the capacity below which the force passes unchanged; above it the soft limit bends
  // smoothly (C¹) towards the capacity, which it approaches but never reaches.
  double soft_knee = 0.8;
  // Largest change of the output force per second, N/s (‖Δf‖ ≤ max_rate·dt).
  double max_rate_N_per_s = 300.0;
  // Fastest the grip can physically move, m/s, plus a fixed allowance for encoder quantisation and
  // timing jitter, m. A larger step in one tick is a sensor fault.
  double max_device_speed_m_per_s = 3.0;
  double jump_allowance_m = 0.002;
};

// The soft limit alone (pure function): with r = max_i |f_i|/cap_i, the vector is scaled by g(r)/r where
// g(r) = r for r ≤ knee and g(r) = knee + (1−knee)·tanh((r−knee)/(1−knee)) above: continuous with a
// continuous slope at the knee, and g < 1, so every axis stays strictly inside its capacity.
[[nodiscard]] Vec3 soft_limit(const Vec3& f, const Vec3& capacity, double knee);

struct LimitedForce {
  Vec3 force = Vec3::Zero();  // what to send to the device, N, device frame
  ForceFault fault = ForceFault::None;
  bool soft_limited = false;  // the soft limit changed the request
  bool rate_limited = false;  // the rate limit changed the request
};

class ForceLimiter {
 public:
  ForceLimiter() = default;
  explicit ForceLimiter(const ForceLimitParams& p) : p_(p) {}
  void configure(const ForceLimitParams& p) { p_ = p; reset(); }
  void reset();
  // The caller re-seated the mapping (the cursor placed elsewhere; outside Teleop the grip may have
  // moved unobserved, nothing was rendered). The next finite sample becomes the position reference
  // without a jump check — it is no jump, the guard did not watch — and the force memory is zeroed so
  // the force ramps up from the zero actually rendered. A limiter without a reference (first sample,
  // after a fault) keeps its Recovering tick.
  void reseat();

  // `requested` is the wanted device force (N, device frame); `device_position` the grip position the
  // force was computed from (m, device frame); `dt` the tick, s.
  [[nodiscard]] LimitedForce apply(const Vec3& requested, const Vec3& device_position, double dt);

  // The two halves of apply(), for a loop that must refuse a bad sample before using it:
  // check_sample() guards the device position (and dt); limit() soft-limits and rate-limits a request.
  // After a fault check_sample() has zeroed the force memory, so the next limit() ramps up from zero.
  [[nodiscard]] ForceFault check_sample(const Vec3& device_position, double dt);
  [[nodiscard]] LimitedForce limit(const Vec3& requested, double dt);

  [[nodiscard]] const ForceLimitParams& params() const { return p_; }
  [[nodiscard]] const Vec3& last_force() const { return last_force_; }

 private:
  ForceLimitParams p_{};
  Vec3 last_force_ = Vec3::Zero();
  Vec3 last_position_ = Vec3::Zero();
  bool have_position_ = false;
  bool seat_next_ = false;  // reseat(): the next finite sample re-seats the reference, not checked
};

// Colgate & Schenkel: a virtual wall of stiffness K sampled with period T on a device with physical
// damping b is passive only if b > K·T/2 (+|B| for a virtual damper B, taken here as 0).
// K is the stiffness the HAND feels: a world spring k_vir seen through the workspace scale k_sc is
// K = k_vir·k_sc (a hand step h moves the cursor k_sc·h in the world).
struct PassivityCheck {
  bool passive = false;        // b > K·T/2
  double stiffness_N_per_m = 0.0;
  double max_stiffness_N_per_m = 0.0;  // 2b/T
  double required_damping_Ns_per_m = 0.0;  // K·T/2
};
[[nodiscard]] PassivityCheck check_passivity(double hand_stiffness_N_per_m, double device_damping_Ns_per_m,
                                             double period_s);

}  // namespace vf2::haptic
