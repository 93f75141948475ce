#pragma once
// The teleop-mode scenarios (orientation-mode, stream-length) with the variants their negative
// controls run: the same script with the mode's button never pressed must fail the pass criteria.
#include "vf2/hil/scenario.hpp"

namespace vf2::hil {

struct TeleopModeVariant {
  bool press_button = true;  // false: the negative control (the grip moves, the mode's button is not held)
  // 1/m, the held spot's slope vf2.k_s_held_per_m (3.28); 0 = the shipped configuration's (default_app_params,
  // equal to config/sim.toml's and bridge_pc.toml's, a test checks). The negative control sets k_s_per_m's 200.
  double k_s_held = 0.0;
  bool hold_stream_length = true;  // stream-length: false = the thesis's (3.30) in position mode, J7 free
  double axis_point_weight = 0.0;  // six-dof: K_att of the two axis points / K_att (0 = the shipped value)
  bool use_pose = true;      // six-dof: false = the negative control, the runtime's haptic loop set to the
                             // 3-DOF kind (the stylus's orientation dropped, as before #17)
};

[[nodiscard]] ScenarioSummary run_orientation_mode_variant(const ScenarioOptions& opt, const TeleopModeVariant& v);
[[nodiscard]] ScenarioSummary run_stream_length_variant(const ScenarioOptions& opt, const TeleopModeVariant& v);
[[nodiscard]] ScenarioSummary run_six_dof_variant(const ScenarioOptions& opt, const TeleopModeVariant& v);

}  // namespace vf2::hil
