#include "vf2/core/robot_model.hpp"

#include <cmath>

namespace vf2 {

void index_joints(RobotModel& m) {
  m.joint_frame.fill(0);
  for (int i = 0; i < m.frame_count && i < kMaxFrames; ++i) {
    const FrameSpec& f = m.frames[static_cast<std::size_t>(i)];
    if (f.slot != JointSlot::None && f.joint >= 0 && f.joint < kJoints)
      m.joint_frame[static_cast<std::size_t>(f.joint)] = i + 1;
  }
  // The same std::cos/std::sin calls frame_transform makes, so the cached values have the same bits.
  for (int i = 0; i < kMaxFrames; ++i) {
    const FrameSpec& f = m.frames[static_cast<std::size_t>(i)];
    FrameTrig& t = m.trig[static_cast<std::size_t>(i)];
    t.theta = f.theta;
    t.cos_theta = std::cos(f.theta);
    t.sin_theta = std::sin(f.theta);
    t.alpha = f.alpha;
    t.cos_alpha = std::cos(f.alpha);
    t.sin_alpha = std::sin(f.alpha);
    t.valid = true;
  }
}

Status check_model(const RobotModel& m, int* offender) {
  auto fail = [&](int who) {
    if (offender != nullptr) *offender = who;
    return Status::InvalidArgument;
  };
  if (m.frame_count < 1 || m.frame_count > kMaxFrames) return fail(0);
  std::array<int, kJoints> drivers{};
  for (int i = 0; i < m.frame_count; ++i) {
    const FrameSpec& f = m.frames[static_cast<std::size_t>(i)];
    const bool has_joint = f.slot != JointSlot::None;
    if (has_joint != (f.joint >= 0)) return fail(i + 1);
    if (f.joint >= kJoints) return fail(i + 1);
    if (!(std::isfinite(f.theta) && std::isfinite(f.alpha) && std::isfinite(f.a) && std::isfinite(f.b)))
      return fail(i + 1);
    if (f.sign != 1.0 && f.sign != -1.0) return fail(i + 1);
    if (has_joint) {
      const auto j = static_cast<std::size_t>(f.joint);
      ++drivers[j];
      const bool prismatic = f.slot == JointSlot::B;
      if (prismatic != (m.joints[j].type == JointType::Prismatic)) return fail(i + 1);
      if (m.joint_frame[j] != i + 1) return fail(i + 1);
    }
  }
  for (int j = 0; j < kJoints; ++j) {
    const JointSpec& s = m.joints[static_cast<std::size_t>(j)];
    if (drivers[static_cast<std::size_t>(j)] != 1) return fail(100 + j);
    if (!(s.min < s.max) || !(s.max_speed > 0.0) || !(s.inertia > 0.0) || !(s.damping >= 0.0) ||
        !(s.stiffness >= 0.0))
      return fail(100 + j);
  }
  if (m.end_effector_frame < 1 || m.end_effector_frame > m.frame_count) return fail(0);
  return Status::Ok;
}

RobotModel thesis_vm6083_model() {
  constexpr double d = kDegToRad;
  constexpr double mm = kMmToM;
  RobotModel m;
  // Table 3.1 as read in core/README.md ("Reading Table 3.1"):
  //          θ (rad)    α (rad)     a (m)       b (m)        slot              joint
  m.frames[0] = {-90 * d, 0.0, 0.0, 290 * mm, JointSlot::Theta, 0, 1.0};   // J1: θ1 = q1 − 90°
  // Frames 2-3, the shoulder: α2 = −90° (lost in print) and α3 = 180° (printed 90°) put J2's axis 475 mm up
  // and 180 mm in front of J1's, the VM-6083's geometry; α2 + α3 = 90° keeps frames 4-13 as printed.
  m.frames[1] = {0.0, -90 * d, 0.0, 185 * mm, JointSlot::None, -1, 1.0};
  m.frames[2] = {0.0, 180 * d, 0.0, 180 * mm, JointSlot::None, -1, 1.0};
  m.frames[3] = {0.0, -90 * d, -170 * mm, 0.0, JointSlot::Alpha, 1, 1.0};  // J2: α4 = q2 − 90°
  m.frames[4] = {0.0, 0.0, 0.0, 385 * mm, JointSlot::None, -1, 1.0};
  m.frames[5] = {0.0, 0.0, 170 * mm, 0.0, JointSlot::Alpha, 2, 1.0};       // J3: α6 = q3
  m.frames[6] = {0.0, -90 * d, 0.0, 100 * mm, JointSlot::None, -1, 1.0};
  m.frames[7] = {0.0, 0.0, 0.0, 116 * mm, JointSlot::Theta, 3, 1.0};      // J4: θ8 = q4 (α8 read as 0)
  m.frames[8] = {0.0, 0.0, 0.0, 329 * mm, JointSlot::Alpha, 4, 1.0};      // J5: α9 = q5
  m.frames[9] = {0.0, 0.0, 0.0, 90 * mm, JointSlot::Theta, 5, 1.0};       // J6: θ10 = q6
  m.frames[10] = {0.0, -90 * d, 0.0, 92 * mm, JointSlot::None, -1, 1.0};
  m.frames[11] = {0.0, 110 * d, 0.0, 267 * mm, JointSlot::None, -1, 1.0};
  m.frames[12] = {0.0, 0.0, 0.0, 97 * mm, JointSlot::B, 6, 1.0};          // J7: b13 = 97 mm + q7
  m.frame_count = 13;
  m.end_effector_frame = 13;

  // Joint ranges of Table 3.1. Speeds, inertias and damping are ours (the thesis gives none
  // except the human-factor damping levels): see core/README.md.
  //          type                 min         max         max speed     I      β      κ
  m.joints[0] = {JointType::Revolute, -170 * d, 170 * d, 180 * d, 0.05, 0.20, 0.0};
  m.joints[1] = {JointType::Revolute, -100 * d, 100 * d, 150 * d, 0.05, 0.35, 0.0};
  m.joints[2] = {JointType::Revolute, -70 * d, 160 * d, 180 * d, 0.05, 0.35, 0.0};
  m.joints[3] = {JointType::Revolute, -90 * d, 90 * d, 270 * d, 0.02, 0.10, 0.0};
  m.joints[4] = {JointType::Revolute, -90 * d, 90 * d, 270 * d, 0.02, 0.10, 0.0};
  m.joints[5] = {JointType::Revolute, -180 * d, 180 * d, 400 * d, 0.01, 0.05, 0.0};
  m.joints[6] = {JointType::Prismatic, 100 * mm, 500 * mm, 500 * mm, 0.5, 5.0, 0.0};
  index_joints(m);
  return m;
}

}  // namespace vf2
