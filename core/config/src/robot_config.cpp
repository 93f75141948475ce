#include "vf2/config/robot_config.hpp"

#include <cmath>
#include <string>

namespace vf2::config {

namespace {

constexpr double kDeg = kDegToRad;
constexpr double kMm = kMmToM;

Pose read_base(Section s) {
  const Vec3 p = s.vec3({"position_mm", "mm", "platform pose on its rail: position of frame 0 in the world"},
                        Vec3::Zero(), Range{-1e6, 1e6});
  const Vec3 rpy = s.vec3({"rpy_deg", "deg", "platform orientation: roll, pitch, yaw (R = Rz(yaw)·Ry(pitch)·Rx(roll))"},
                          Vec3::Zero(), Range{-360, 360});
  s.finish();
  Pose base;
  base.p = p * kMm;
  base.R = (Eigen::AngleAxisd(rpy[2] * kDeg, Vec3::UnitZ()) * Eigen::AngleAxisd(rpy[1] * kDeg, Vec3::UnitY()) *
            Eigen::AngleAxisd(rpy[0] * kDeg, Vec3::UnitX()))
               .toRotationMatrix();
  return base;
}

}  // namespace

RobotModel read_robot(Section& s) {
  const RobotModel thesis = thesis_vm6083_model();
  if (!s.present() && s.schema() == nullptr) return thesis;  // no [robot]: the thesis model

  RobotModel m;
  (void)s.string({"name", "", "free text naming the robot model"}, std::string("DENSO VM-6083 + blast nozzle"));
  m.base = read_base(s.sub({"base", "", "the base transform in front of the chain (3.4)"}));

  const std::size_t nframes = s.tables(
      {"frames", "", "the chain, one table per frame (Table 3.1, read with (3.1)-(3.3))"},
      static_cast<std::size_t>(kMaxFrames),
      [&](Section& f, std::size_t i) {
        FrameSpec spec;
        spec.theta = f.number({"theta_deg", "deg", "θ_i: rotation about z_(i-1); the offset when slot = \"theta\""},
                              0.0, Range{-360, 360}) * kDeg;
        spec.alpha = f.number({"alpha_deg", "deg", "α_i: rotation about x_i; the offset when slot = \"alpha\""},
                              0.0, Range{-360, 360}) * kDeg;
        spec.a = f.number({"a_mm", "mm", "a_i: length along x_i"}, 0.0, Range{-1e4, 1e4}) * kMm;
        spec.b = f.number({"b_mm", "mm", "b_i: length along z_(i-1); the offset when slot = \"b\""}, 0.0,
                          Range{-1e4, 1e4}) * kMm;
        const auto errors_before_joint = f.diagnostics().errors.size();
        const auto joint = f.integer({"joint", "", "joint number 1-7 driving this frame, 0 for a fixed frame"}, 0,
                                     Range{0, kJoints});
        const std::size_t slot = f.choice({"slot", "", "which parameter the joint variable drives"},
                                          {"none", "theta", "alpha", "b"}, joint > 0 ? std::optional<std::size_t>{}
                                                                                     : std::optional<std::size_t>{0});
        spec.sign = static_cast<double>(
            f.integer({"sign", "", "direction of the joint variable: 1 or -1"}, 1, Range{-1, 1}));
        if (spec.sign == 0.0) f.error("sign", "must be 1 or -1", "0");
        spec.slot = static_cast<JointSlot>(slot);
        spec.joint = static_cast<std::int8_t>(joint - 1);
        if (joint > 0 && spec.slot == JointSlot::None)
          f.error("slot", "a frame driven by a joint needs slot = \"theta\", \"alpha\" or \"b\"", "\"none\"");
        const bool joint_was_bad = f.diagnostics().errors.size() != errors_before_joint;
        if (joint == 0 && spec.slot != JointSlot::None && !joint_was_bad)
          f.error("slot", "a fixed frame (joint = 0) must have slot = \"none\"");
        if (i < m.frames.size()) m.frames[i] = spec;
      },
      false);

  const std::size_t njoints = s.tables(
      {"joints", "", "one table per joint, J1..J7 in order"}, static_cast<std::size_t>(kJoints),
      [&](Section& j, std::size_t i) {
        JointSpec spec;
        // Built with append, not `"J" + std::to_string(...)`: g++ 12 at -O3 reports a false -Werror=restrict in
        // the inlined operator+(const char*, string&&) (GCC PR 105329); append takes another path in libstdc++.
        std::string default_name("J");
        default_name.append(std::to_string(i + 1));
        (void)j.string({"name", "", "joint name for messages"}, default_name);
        const std::size_t type = j.choice({"type", "", "revolute (angles in degrees) or prismatic (lengths in mm)"},
                                          {"revolute", "prismatic"}, std::nullopt);
        spec.type = type == 1 ? JointType::Prismatic : JointType::Revolute;
        // While generating the reference document (no table) both unit variants are recorded.
        const bool documenting = j.schema() != nullptr && !j.present();
        if (spec.type == JointType::Revolute || documenting) {
          spec.min = j.number({"min_deg", "deg", "lower joint limit (revolute)"}, std::nullopt, Range{-720, 720}) * kDeg;
          spec.max = j.number({"max_deg", "deg", "upper joint limit (revolute)"}, std::nullopt, Range{-720, 720}) * kDeg;
          spec.max_speed = j.number({"max_speed_deg_s", "deg/s", "maximum joint speed at 100 % override (revolute)"},
                                    std::nullopt, Range{0, 3600, true}) * kDeg;
        }
        if (spec.type == JointType::Prismatic || documenting) {
          spec.min = j.number({"min_mm", "mm", "lower joint limit (prismatic)"}, std::nullopt, Range{-1e4, 1e4}) * kMm;
          spec.max = j.number({"max_mm", "mm", "upper joint limit (prismatic)"}, std::nullopt, Range{-1e4, 1e4}) * kMm;
          spec.max_speed = j.number({"max_speed_mm_s", "mm/s", "maximum joint speed at 100 % override (prismatic)"},
                                    std::nullopt, Range{0, 1e5, true}) * kMm;
        }
        spec.inertia = j.number({"inertia", "kg·m² (kg for prismatic)", "I_jj of (3.7)"}, std::nullopt,
                                Range{0, 1e4, true});
        spec.damping = j.number({"damping", "N·m·s/rad (N·s/m for prismatic)", "β_jj of (3.7)"}, std::nullopt,
                                Range{0, 1e5});
        spec.stiffness = j.number({"stiffness", "N·m/rad (N/m for prismatic)", "κ_jj of (3.7)"}, 0.0, Range{0, 1e6});
        if (!(spec.min < spec.max) && !documenting)
          j.error(spec.type == JointType::Revolute ? "max_deg" : "max_mm", "upper limit must be above the lower limit (" + format_number(spec.min) + " .. " +
                                 format_number(spec.max) + " SI)");
        if (i < m.joints.size()) m.joints[i] = spec;
      },
      false);
  m.end_effector_frame = static_cast<int>(
      s.integer({"end_effector_frame", "", "frame number of the blasting spot (13 in Table 3.1, (3.6))"},
                std::nullopt, Range{1, kMaxFrames}));
  s.finish();
  if (s.schema() != nullptr && !s.present()) return thesis;

  const auto errors_before = s.diagnostics().errors.size();
  if (nframes == 0) s.error("frames", "at least one [[robot.frames]] table is required");
  if (njoints != static_cast<std::size_t>(kJoints))
    s.error("joints", "exactly " + std::to_string(kJoints) + " [[robot.joints]] tables are required, found " +
                          std::to_string(njoints));
  m.frame_count = static_cast<int>(nframes);
  if (m.end_effector_frame > m.frame_count)
    s.error("end_effector_frame", "must name one of the " + std::to_string(m.frame_count) + " frames",
            std::to_string(m.end_effector_frame));
  if (s.diagnostics().errors.size() != errors_before) return thesis;
  index_joints(m);

  int offender = 0;
  if (check_model(m, &offender) != Status::Ok) {
    if (offender >= 100) {
      s.error("joints[" + std::to_string(offender - 100) + "]",
              "joint J" + std::to_string(offender - 99) +
                  " must be driven by exactly one frame whose slot matches its type (theta/alpha for revolute, "
                  "b for prismatic)");
    } else {
      s.error("frames[" + std::to_string(offender - 1) + "]",
              "frame " + std::to_string(offender) + " is inconsistent: its joint, slot and the joint's type "
              "must agree, and each joint drives exactly one frame");
    }
    return thesis;
  }
  return m;
}

}  // namespace vf2::config
