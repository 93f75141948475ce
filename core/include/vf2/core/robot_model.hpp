#pragma once
// The kinematic chain and joint dynamics of the extended manipulator, as data (thesis §3.3.1).
//
// Each frame i carries four parameters (θ_i, α_i, a_i, b_i) read with (3.1)–(3.3):
//   ⁱ⁻¹R_i = Rz(θ_i)·Rx(α_i),   ⁱ⁻¹p_i = (a_i cos θ_i, a_i sin θ_i, b_i).
// At most one of them carries a joint variable: value = offset + sign · q_j, where the offset is the
// parameter as written in the table (e.g. θ_1 = q_1 − 90° has offset −90°, sign +1).
#include <array>
#include <cstdint>

#include "vf2/core/types.hpp"

namespace vf2 {

enum class JointSlot : std::uint8_t {
  None = 0,  // a fixed frame
  Theta,     // revolute about z_{i-1} (the joint sits at the origin of frame i-1)
  Alpha,     // revolute about x_i    (the joint sits at the origin of frame i)
  B,         // prismatic along z_{i-1}
};

struct FrameSpec {
  double theta = 0.0;  // rad (the offset when slot == Theta)
  double alpha = 0.0;  // rad (the offset when slot == Alpha)
  double a = 0.0;      // m
  double b = 0.0;      // m (the offset when slot == B)
  JointSlot slot = JointSlot::None;
  std::int8_t joint = -1;  // 0-based joint index driving this frame, -1 for none
  double sign = 1.0;       // ±1: direction of the joint variable
};

// cos/sin of a frame's constant angles, taken once by index_joints so that forward kinematics does not
// recompute them every tick (20 of the 26 sin/cos of the thesis chain are of constant angles). Each value
// carries the angle it was taken of: forward_kinematics uses it only while the frame's angle still has
// exactly those bits, so a frame edited after index_joints is recomputed (correct, just not cached).
struct FrameTrig {
  bool valid = false;
  double theta = 0.0, cos_theta = 1.0, sin_theta = 0.0;  // of FrameSpec::theta (unused when slot == Theta)
  double alpha = 0.0, cos_alpha = 1.0, sin_alpha = 0.0;  // of FrameSpec::alpha (unused when slot == Alpha)
};

enum class JointType : std::uint8_t { Revolute, Prismatic };

struct JointSpec {
  JointType type = JointType::Revolute;
  double min = 0.0;        // rad or m
  double max = 0.0;        // rad or m
  double max_speed = 0.0;  // rad/s or m/s, at 100 % speed override
  double inertia = 1.0;    // I_jj of (3.7): kg·m² or kg
  double damping = 0.0;    // β_jj of (3.7): N·m·s/rad or N·s/m
  double stiffness = 0.0;  // κ_jj of (3.7): N·m/rad or N/m
};

struct RobotModel {
  std::array<FrameSpec, kMaxFrames> frames{};
  int frame_count = 0;
  std::array<JointSpec, kJoints> joints{};
  // For each joint, the frame whose parameter it drives (1-based frame number as in Table 3.1).
  std::array<int, kJoints> joint_frame{};
  Pose base{};  // world pose of frame 0: the platform on its rail (in front of the chain)
  int end_effector_frame = 0;  // the blasting spot, frame 13 in the thesis model (3.6)
  std::array<FrameTrig, kMaxFrames> trig{};  // derived from frames by index_joints (see FrameTrig)
};

// Checks the chain's internal consistency (every joint driven by exactly one frame, slots match
// joint types, limits ordered). Returns Status::Ok or InvalidArgument; `frame_or_joint` names the
// first offender (frame number, or 100 + joint index).
[[nodiscard]] Status check_model(const RobotModel& m, int* frame_or_joint = nullptr);

// Fills joint_frame and trig from the frames (call after editing frames).
void index_joints(RobotModel& m);

// The thesis's extended DENSO VM-6083 (Table 3.1, 13 frames, 7 joints), as read in core/README.md.
[[nodiscard]] RobotModel thesis_vm6083_model();

}  // namespace vf2
