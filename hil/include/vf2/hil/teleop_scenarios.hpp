#pragma once
// The teleop-mode scenarios (orientation-mode, stream-length) with the variants their negative
// controls run: the same script with the mode's button never pressed must fail the pass criteria.
#include "vf2/hil/scenario.hpp"

namespace vf2::hil {

struct TeleopModeVariant {
  bool press_button = true;  // false: the negative control (the grip moves, the mode's button is not held)
  double k_s = 2000.0;       // 1/m, the controller's attraction slope (3.28) in this scenario (see its report)
  bool use_pose = true;      // six-dof: false = the negative control, the runtime's haptic loop set to the
                             // 3-DOF kind (the stylus's orientation dropped, as before #17)
};

[[nodiscard]] ScenarioSummary run_orientation_mode_variant(const ScenarioOptions& opt, const TeleopModeVariant& v);
[[nodiscard]] ScenarioSummary run_stream_length_variant(const ScenarioOptions& opt, const TeleopModeVariant& v);
[[nodiscard]] ScenarioSummary run_six_dof_variant(const ScenarioOptions& opt, const TeleopModeVariant& v);

}  // namespace vf2::hil
