#include "vf2/core/haptic/haptic_loop.hpp"

namespace vf2::haptic {

void HapticLoop::configure(const HapticLoopParams& p) {
  p_ = p;
  // One physical bound: the hand speed the mapping integrates is the grip speed the guard accepts.
  p_.workspace.max_hand_speed_m_per_s = p.limits.max_device_speed_m_per_s;
  mapper_.configure(p_.workspace);
  three_.configure(p.three_dof);
  limiter_.configure(p.limits);
  last_ = HapticLoopOutput{};
}

void HapticLoop::reset() {
  mapper_.reset();
  three_.reset();
  limiter_.reset();
  last_ = HapticLoopOutput{};
}

HapticLoopOutput HapticLoop::step(const DeviceSample& sample, const RobotFeedback& robot, double dt) {
  HapticLoopOutput out = last_;  // targets held on a refused tick
  out.wrench = DeviceWrench{};
  out.soft_limited = out.rate_limited = false;
  out.hfsc = HfscResult{};

  const bool robot_ok = robot.p_e1.allFinite() && robot.p_e2.allFinite() && robot.p_e3.allFinite() &&
                        robot.R_e.allFinite() && robot.v_e1.allFinite();
  const bool orientation_ok = p_.device == DeviceKind::ThreeDof || sample.orientation.allFinite();
  out.fault = limiter_.check_sample(sample.position, dt);
  if (out.fault == ForceFault::None && (!robot_ok || !orientation_ok)) {
    limiter_.reset();
    out.fault = ForceFault::NonFiniteInput;
  }
  if (out.fault == ForceFault::NonFiniteInput || out.fault == ForceFault::PositionJump) {
    // A refused step is not motion: the mapping is re-seated on the held cursor, so the next accepted
    // sample starts from there at rest instead of integrating the jump as hand speed in (4.27)/(4.28)
    // (an accepted 100 mm jump moved the origin by metres) and moving the cursor by k_sc·jump.
    mapper_.place_cursor(mapper_.state().cursor_world);
    out.status = Status::NonFiniteInput;
    last_ = out;
    return out;  // zero force, state held
  }

  const bool six = p_.device != DeviceKind::ThreeDof;
  const Vec3 h_n_a = six ? Vec3(sample.orientation.col(2)) : Vec3::Zero();
  const Status ms = mapper_.update(sample.position, h_n_a, dt);
  if (ms != Status::Ok) {
    limiter_.reset();
    out.status = ms;
    out.fault = ForceFault::NonFiniteInput;
    last_ = out;
    return out;
  }
  out.status = Status::Ok;
  out.mapping = mapper_.state();
  const Mat3& R = mapper_.rotation();

  Vec3 spring_world = Vec3::Zero();
  Vec3 moment_world = Vec3::Zero();
  if (!six) {
    const ThreeDofResult r = three_.update(out.mapping.cursor_world, ThreeDofRobot{robot.p_e1, robot.p_e2},
                                           sample.grip_button, dt);
    out.orientation_mode = r.orientation_mode;
    out.target_count = r.orientation_mode ? 2 : 1;
    out.targets = {r.target1, r.target2, Vec3::Zero()};
    out.f_att = {r.f_att1, r.f_att2, Vec3::Zero()};
    spring_world = r.f_h_world;
  } else {
    SixDofCursor c{out.mapping.cursor_world, R * sample.orientation};
    SixDofRobot e{robot.p_e1, robot.p_e2, robot.p_e3, robot.R_e};
    const SixDofResult r = six_dof_forces(c, e, p_.six_dof);
    out.orientation_mode = false;
    out.target_count = 3;
    out.targets = r.targets;
    out.f_att = r.f_att;
    spring_world = r.force_world;
    moment_world = r.moment_world;
  }

  out.spring_force_device = R.transpose() * spring_world;
  out.hfsc = hfsc_force(p_.hfsc, spring_world.norm(), robot.v_e1, out.mapping.k_sc, R);

  DeviceWrench w = to_device(spring_world, moment_world, R, p_.device);
  LimitedForce lf;  // zero on the re-seat tick: nothing is rendered until the reference is trusted
  if (out.fault != ForceFault::Recovering) lf = limiter_.limit(w.force + out.hfsc.force_device, dt);
  w.force = lf.force;
  if (out.fault == ForceFault::None && lf.fault != ForceFault::None) out.fault = lf.fault;
  out.wrench = w;
  out.soft_limited = lf.soft_limited;
  out.rate_limited = lf.rate_limited;
  last_ = out;
  return out;
}

}  // namespace vf2::haptic
