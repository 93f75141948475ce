#pragma once
// What the operator's device drives in Teleop: the haptic loop's target set turned into the
// controller's Targets, one interaction mode per tick (thesis §4.2, Figs. 4.6 and 4.8):
//
//   Position      (3-DOF, no button)  the spot follows the cursor (3.30), one point, and J7 holds the
//                 operator's l_s (decision, boards/README.md): the spot's attraction acts on J1–J6 and
//                 J7 is pulled to l_s in joint space (Targets::hold_stream_length), so the generalized
//                 pull stays that of one point ((4.36)); the thesis's (3.30) lets J7 move with the spot.
//   Orientation   (3-DOF, button 2)   (4.8)–(4.10): the spot stays locked where it was at the press
//                 (held with the steeper slope vf2.k_s_held_per_m, Targets::spot_held), the cursor drives
//                 the nozzle exit p_e2: n_t = unit(p_t − p_a2), the stream axis through the locked spot
//                 and the cursor's point, l_s held.
//   StreamLength  (3-DOF, button 3)   the spot and the stream direction stay locked, the cursor drives
//                 the nozzle exit along the locked axis: l_s changes by the cursor's motion along it
//                 (moving the grip away from the surface lengthens the stream), clamped to the J7 range.
//   SixDof        (6-DOF stylus)      (4.17)–(4.19): the three points of the stylus pose; the spot on
//                 the tip, the axis n_a, the bend toward the third point; l_s held.
//
// The cursor's distance to the spot along the axis is not the stream length in Orientation mode (the
// radial part is dropped: only the direction is taken), so the operator tilts the nozzle without
// changing J7; the spring of (4.10) still renders that radial offset, felt as the stream's rod.
// Pure: no I/O, no allocation, fixed-size state.
#include <cstdint>

#include "vf2/core/controller.hpp"
#include "vf2/core/haptic/haptic_loop.hpp"

namespace vf2::runtime {

enum class TeleopMode : std::uint8_t { Position, Orientation, StreamLength, SixDof };
[[nodiscard]] const char* to_string(TeleopMode m);
// The telemetry column teleop_mode and the viewer's state field: 1 position … 4 six-dof (0 = not in Teleop).
[[nodiscard]] constexpr std::uint8_t telemetry_code(TeleopMode m) { return static_cast<std::uint8_t>(static_cast<unsigned>(m) + 1u); }

struct TeleopTargetParams {
  double stream_length_min = 0.1;  // m: the stream length (q7 of J7) is kept within [min, max]
  double stream_length_max = 0.5;  //    (Table 3.1's J7 range, 100–500 mm)
  double stream_offset = 0.097;    // m: nozzle exit (frame 12) to spot = stream_offset + q7 (b13, Table 3.1)
  bool hold_stream_length = true;  // position mode holds J7 at l_s; false = the thesis's (3.30), J7 free
};

class TeleopTargets {
 public:
  TeleopTargets() = default;
  explicit TeleopTargets(const TeleopTargetParams& p) : p_(p) {}
  // Entering Teleop: the stream length held is where J7 is now (clamped).
  void reset(double q7);
  // One tick: `h` the haptic loop's output of this tick, `stream_button` the stream-length button,
  // `n_e` the current stream direction (3.26). Returns the controller's targets.
  [[nodiscard]] Targets update(const haptic::HapticLoopOutput& h, bool stream_button, const Vec3& n_e);

  [[nodiscard]] TeleopMode mode() const { return mode_; }
  [[nodiscard]] double stream_length() const { return l_s_; }  // m, q7 held or set by the operator
  // Nozzle exit to spot for the haptic loop's 6-DOF l_s (4.17): stream_offset + q7.
  [[nodiscard]] double exit_to_spot() const { return p_.stream_offset + l_s_; }
  [[nodiscard]] const TeleopTargetParams& params() const { return p_; }

 private:
  [[nodiscard]] double clamp_length(double l) const;

  TeleopTargetParams p_{};
  TeleopMode mode_ = TeleopMode::Position;
  double l_s_ = 0.2;
  Vec3 locked_direction_ = Vec3::UnitX();  // StreamLength: n_t at the press
  double base_length_ = 0.2;               // StreamLength: l_s at the press
  double base_projection_ = 0.0;           // StreamLength: (p_t − p_a2)·n_t at the press
};

}  // namespace vf2::runtime
