#pragma once
// vf2ctl robot check-model: is our kinematic model the robot's? At a set of poses, the controller's
// own flange pose ($C, line protocol v1.1) is compared with vf2's forward kinematics of the joints the
// controller reports, converted with [robot_link]'s joint convention. Then each model parameter that
// could be wrong (a frame's a or b, a fixed frame's angle, a joint's zero or sign) is tried alone: the
// one whose correction best removes the error is the likely culprit. Poses that cannot tell two
// parameters apart (e.g. the heights of frames 1 and 2 both lift everything above them) are reported
// as equally likely, never as a guess.
//
// Not on the real-time path: allocates, runs once per commissioning.
#include <array>
#include <span>
#include <string>
#include <vector>

#include "vf2/config/robot_link_config.hpp"
#include "vf2/core/robot_model.hpp"

namespace vf2ctl {

struct ModelCheckPose {
  std::array<double, 6> q_controller{};  // rad, the joints as the controller reports them ($S)
  vf2::Pose controller_flange{};         // the controller's own flange pose ($C), base frame, metres
};

struct PoseDifference {
  vf2::Vec3 position_m = vf2::Vec3::Zero();  // model − controller
  double position_norm_m = 0.0;
  double approach_deg = 0.0;  // angle between the flange z axes (the direction out of the flange)
  double rotation_deg = 0.0;  // the whole rotation between the two flange frames
};

struct ParameterFix {
  std::string name;         // "frame 2 b", "J2 zero", "J3 sign"
  std::string key;          // where it lives: "robot.frames[1].b_mm", "robot_link.joint_zero_deg[1]"
  std::string unit;         // "mm", "deg", ""
  double current = 0.0;     // in `unit`
  double suggested = 0.0;   // in `unit`
  double rms_after_mm = 0.0;  // residual of the combined position/orientation error after this fix alone
  std::vector<std::string> equally_likely;  // other parameters these poses cannot tell from this one
};

struct ModelCheckResult {
  std::vector<PoseDifference> poses;
  double rms_mm = 0.0;            // combined residual: position (mm) and orientation (0.5 m lever arm)
  double max_position_mm = 0.0;
  double max_rotation_deg = 0.0;
  bool within_tolerance = false;  // every pose within both tolerances
  std::vector<ParameterFix> best_single;  // the three best single-parameter fixes, best first
  std::vector<ParameterFix> combined;     // greedy: fixes applied one after another until within tolerance
  double rms_after_combined_mm = 0.0;
};

struct ModelCheckTolerance {
  double position_mm = 1.0;
  double rotation_deg = 0.2;
};

// The orientation error enters the residual as a displacement at this lever arm, so that 1° weighs as
// much as 8.7 mm: roughly where the nozzle's spot is from the flange.
inline constexpr double kOrientationLeverArm_m = 0.5;

// Compares and explains. `flange_frame` is the model frame the controller's flange pose belongs to
// (10 in the thesis model: J5 + 90 mm). The model's base pose is ignored (the controller reports in its
// own base frame). Needs at least one pose; the explanation needs at least three (below that it is empty).
[[nodiscard]] ModelCheckResult check_model(const vf2::RobotModel& model, const vf2::config::RobotLinkConfig& link,
                                           int flange_frame, std::span<const ModelCheckPose> poses,
                                           ModelCheckTolerance tolerance = {});

// A safe built-in set of poses (model joints, degrees for J1–J6) that moves every joint away from zero
// and away from the wrist singularity; within the thesis model's limits with a margin.
[[nodiscard]] std::vector<std::array<double, 6>> builtin_check_poses_deg();

}  // namespace vf2ctl
