#include "vf2/core/haptic/force_generation.hpp"

#include <cmath>

namespace vf2::haptic {

double attractive_magnitude(double d, const AttractiveParams& p) {
  return field::attractive_magnitude(d, p.k_att_N, p.k_s_per_m, p.eps0);  // (4.7) = (3.28)
}

Vec3 attractive_force(const Vec3& point, const Vec3& target, const AttractiveParams& p) {
  return field::attractive_force(point, target, p.k_att_N, p.k_s_per_m, p.eps0);  // (4.6)–(4.7) = (3.28)
}

double attractive_stiffness(const AttractiveParams& p) {
  return field::attractive_elastic_modulus(p.k_att_N, p.k_s_per_m);  // (4.30)
}

void ThreeDofForceGenerator::reset() {
  orientation_ = false;
  started_ = false;
  locked_target_.setZero();
  offset_.setZero();
  force_carry_.setZero();
  last_f_h_.setZero();
}

ThreeDofResult ThreeDofForceGenerator::update(const Vec3& cursor, const ThreeDofRobot& robot, bool grip_button,
                                              double dt) {
  if (!started_) {
    started_ = true;
    orientation_ = grip_button;
    locked_target_ = robot.p_e1;
    offset_.setZero();
    force_carry_.setZero();
  }
  const bool switched = grip_button != orientation_;
  if (grip_button && !orientation_) {
    // Enter orientation control: lock the blast spot where it is (0_p_t) and let the cursor take the
    // second point from where that point is now.
    locked_target_ = robot.p_e1;
    offset_ = robot.p_e2 - cursor;
    orientation_ = true;
  } else if (!grip_button && orientation_) {
    // Back to position control: the cursor takes the blast spot from where it is now.
    offset_ = robot.p_e1 - cursor;
    orientation_ = false;
  }

  ThreeDofResult r;
  r.orientation_mode = orientation_;
  const double decay = p_.offset_decay_s > 0.0 ? std::exp(-dt / p_.offset_decay_s) : 0.0;
  if (!orientation_) {
    offset_ *= decay;
    r.target1 = cursor + offset_;
    r.f_att1 = attractive_force(robot.p_e1, r.target1, p_.attractive);  // (4.6, 4.7)
    r.f_h_world = p_.k_vir_N_per_m * (robot.p_e1 - r.target1);          // (4.5)
  } else {
    r.target1 = locked_target_;
    r.target2 = cursor + offset_;
    r.f_att1 = attractive_force(robot.p_e1, r.target1, p_.attractive);  // (4.8)
    r.f_att2 = attractive_force(robot.p_e2, r.target2, p_.attractive);  // (4.9)
    r.f_h_world = p_.k_vir_N_per_m * (robot.p_e2 - r.target2);          // (4.10)
  }
  // The switch's force step carried over and faded out (continuity of the felt force).
  if (switched) force_carry_ = p_.offset_decay_s > 0.0 ? Vec3(last_f_h_ - r.f_h_world) : Vec3::Zero();
  else force_carry_ *= decay;
  r.f_h_world += force_carry_;
  last_f_h_ = r.f_h_world;
  return r;
}

Vec3 torsion_moment(const Vec3& n_a, const Vec3& n_e, double k_torsion) {
  const Vec3 axis = n_a.cross(n_e);
  const double s = axis.norm();
  if (!(s > 0.0)) return Vec3::Zero();  // aligned (or exactly opposite: no defined axis)
  const double angle = std::atan2(s, n_a.dot(n_e));
  return k_torsion * angle * (axis / s);  // (4.16)
}

SixDofResult six_dof_forces(const SixDofCursor& c, const SixDofRobot& e, const SixDofParams& p) {
  SixDofResult r;
  const Vec3 n_a = c.R_a.col(2);  // (4.4)
  const Vec3 n_e = e.R_e.col(2);  // (3.26)
  r.targets[0] = c.p_a1;
  r.targets[1] = c.p_a1 - n_a * p.stream_length_m;  // (4.17)
  // (4.18): the third point keeps its place relative to the first, expressed in the end-effector's
  // own frame and carried into the stylus frame: p_a3 = p_a1 + R_a·R_eᵀ·(p_e3 − p_e1).
  r.targets[2] = c.p_a1 + c.R_a * (e.R_e.transpose() * (e.p_e3 - e.p_e1));
  const std::array<Vec3, 3> pe{e.p_e1, e.p_e2, e.p_e3};
  for (std::size_t n = 0; n < 3; ++n) {
    r.f_att[n] = attractive_force(pe[n], r.targets[n], p.attractive);  // (4.19)
    r.f_h[n] = p.k_vir_N_per_m * (pe[n] - r.targets[n]);                // (4.20)
  }
  r.force_world = r.f_h[0] + r.f_h[1] + r.f_h[2];  // (4.21)
  // f_h2 and f_h3 act at p_a2 and p_a3; moved to the tip they add (p_an − p_a1) × f_hn.
  r.moment_world = (r.targets[1] - c.p_a1).cross(r.f_h[1]) + (r.targets[2] - c.p_a1).cross(r.f_h[2]);
  r.torsion_world = torsion_moment(n_a, n_e, p.k_torsion_Nm_per_rad);
  r.misalignment_rad = std::atan2(n_a.cross(n_e).norm(), n_a.dot(n_e));
  return r;
}

DeviceWrench to_device(const Vec3& force_world, const Vec3& moment_world, const Mat3& R, DeviceKind kind) {
  DeviceWrench w;
  w.force = R.transpose() * force_world;
  const Vec3 m = R.transpose() * moment_world;
  if (kind == DeviceKind::SixDofForce6) {
    w.moment = m;
  } else {
    w.unrendered_moment = m;
    w.moment_dropped = !m.isZero(0.0);
  }
  return w;
}

}  // namespace vf2::haptic
