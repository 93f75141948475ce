#pragma once
// Forward kinematics (3.1)–(3.6), the geometric Jacobian at any point of any link, and the force
// mapping H_i(q, p_f) of (3.14)–(3.22).
#include <array>

#include "vf2/core/robot_model.hpp"

namespace vf2 {

// World poses ⁰T_k of frames k = 0 … frame_count; frames[0] is the base.
struct FrameSet {
  std::array<Pose, kMaxFrames + 1> frames{};
  int count = 0;  // number of chain frames (frames[1..count] are valid)
  [[nodiscard]] const Pose& operator[](int k) const { return frames[static_cast<std::size_t>(k)]; }
};

// (3.4): ⁰T_k = base · Π ⁱ⁻¹T_i. Refuses non-finite q (frames untouched).
[[nodiscard]] Status forward_kinematics(const RobotModel& m, const JointVec& q, FrameSet& out);

// The transform ⁱ⁻¹T_i of one frame at joint values q, (3.1)–(3.3).
[[nodiscard]] Pose frame_transform(const FrameSpec& f, const JointVec& q);

// World position of a point given in the coordinates of link frame k.
[[nodiscard]] inline Vec3 point_on_link(const FrameSet& fk, int k, const Vec3& local) { return fk[k].apply(local); }

// True when joint j moves link (frame) i: the joint's frame number is ≤ i.
[[nodiscard]] bool joint_moves_link(const RobotModel& m, int joint, int link);

// Geometric Jacobian of a point p (world) rigidly attached to link i: columns [ω_j; v_j] so that
// [ω; ṗ] = J q̇; columns of joints that do not move link i are exactly zero.
[[nodiscard]] Jacobian point_jacobian(const RobotModel& m, const FrameSet& fk, int link, const Vec3& p_world);

// H_i(q, p_f) of (3.14): Γ = H_i F with F = [σ; f] applied at p_f on link i, = Jᵀ. (3.16)–(3.22) as printed
// build a different matrix (inverted case labels in (3.16), the −S(Δp) block of (3.20) on the moment);
// corrected they give Jᵀ (core/README.md, tests/core/test_force_map_print.cpp).
[[nodiscard]] inline ForceMap force_map(const RobotModel& m, const FrameSet& fk, int link, const Vec3& p_f) {
  return point_jacobian(m, fk, link, p_f).transpose();
}

// Γ contribution of a force F = [σ; f] at p_f on link i, without forming H_i (same arithmetic as Jᵀ F).
[[nodiscard]] JointVec joint_torque(const RobotModel& m, const FrameSet& fk, int link, const Vec3& p_f,
                                    const Vec6& F);

// Direction of the end-effector, ⁰n_e = ⁰R_13 [0 0 1]ᵀ (3.26).
[[nodiscard]] inline Vec3 end_effector_direction(const RobotModel& m, const FrameSet& fk) {
  return fk[m.end_effector_frame].R.col(2);
}

}  // namespace vf2
