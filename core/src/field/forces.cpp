#include "vf2/core/field/forces.hpp"

#include <algorithm>
#include <cmath>

namespace vf2::field {
namespace {
constexpr double kTiny = 1e-12;
// A unit vector perpendicular to n (deterministic: crosses n with the world axis it is least aligned with).
Vec3 any_perpendicular(const Vec3& n) {
  const Vec3 a = n.cwiseAbs();
  Vec3 axis = Vec3::UnitX();
  if (a.y() <= a.x() && a.y() <= a.z()) axis = Vec3::UnitY();
  else if (a.z() <= a.x() && a.z() <= a.y()) axis = Vec3::UnitZ();
  return n.cross(axis).normalized();
}
}  // namespace

double attractive_magnitude(double distance, double k_att, double k_s, double epsilon0) {
  // (3.28): K_att / (1 + e^{-K_s d} / ε0)
  return k_att / (1.0 + std::exp(-k_s * distance) / epsilon0);
}

Vec3 attractive_force(const Vec3& p_e, const Vec3& p_t, double k_att, double k_s, double epsilon0) {
  const Vec3 d = p_t - p_e;
  const double dist = d.norm();
  if (dist < kTiny) return Vec3::Zero();
  return attractive_magnitude(dist, k_att, k_s, epsilon0) * (d / dist);
}

Vec3 attractive_force(const Vec3& p_e, const Vec3& p_t, const AttractiveParams& k) {
  return attractive_force(p_e, p_t, k.k_att1, k.k_s, k.epsilon0);
}

Vec3 attractive_moment(const Vec3& n_e, const Vec3& n_t, const AttractiveParams& k) {
  const double ne = n_e.norm();
  const double nt = n_t.norm();
  if (ne < kTiny || nt < kTiny) return Vec3::Zero();
  const Vec3 c = n_e.cross(n_t) / (ne * nt);
  const double s = c.norm();
  const double cos_angle = n_e.dot(n_t) / (ne * nt);
  const double angle = std::atan2(s, cos_angle);
  Vec3 axis;
  if (s > 1e-9) axis = c / s;
  else if (cos_angle > 0.0) return Vec3::Zero();
  else axis = any_perpendicular(n_e / ne);
  // (3.29): K_att2 / (1 + e^{-K_s θ} / ε0) along n_e × n_t
  return attractive_magnitude(angle, k.k_att2, k.k_s_orient, k.epsilon0) * axis;
}

Vec6 attractive_wrench(const Vec3& p_e, const Vec3& p_t, const Vec3& n_e, const Vec3& n_t, bool use_orientation,
                       const AttractiveParams& k) {
  Vec6 w;
  w.head<3>() = use_orientation ? attractive_moment(n_e, n_t, k) : Vec3::Zero();  // (3.27) / (3.30)
  w.tail<3>() = attractive_force(p_e, p_t, k);
  return w;
}

Vec3 stream_target(const Vec3& p_t1, const Vec3& n_t_unit, double l_s) { return p_t1 - n_t_unit * l_s; }  // (3.33)

Vec3 roll_target(const Vec3& p_t2, const Vec3& n_t_unit, const Vec3& p_e2, const Vec3& p_e3, const Vec3& n_e_unit,
                 const Vec3& roll_reference) {
  const Vec3 v = p_e3 - p_e2;
  const double along = v.dot(n_e_unit);
  const Vec3 perp_v = v - along * n_e_unit;
  const double perp_len = perp_v.norm();
  Vec3 r = roll_reference - roll_reference.dot(n_t_unit) * n_t_unit;
  if (r.norm() < kTiny) {
    // Keep the present roll: carry the current perpendicular direction over to the target axis.
    r = perp_v - perp_v.dot(n_t_unit) * n_t_unit;
    if (r.norm() < kTiny) r = any_perpendicular(n_t_unit);
  }
  r.normalize();
  return p_t2 + along * n_t_unit + perp_len * r;  // ‖p_t3 − p_t2‖ = ‖v‖ = ‖p_e3 − p_e2‖, (3.35)
}

double repulsive_magnitude(double d0, double er, double k_f) {
  if (!(er > 0.0) || d0 >= er) return 0.0;
  return k_f - k_f / (1.0 + std::exp(-10.0 * (d0 - 0.5 * er) / er));  // (3.53)
}

Vec3 repulsive_force(const Vec3& p_cl3, const Vec3& p_obs, double d0, double er, double k_f,
                     const Vec3& fallback_dir) {
  const double m = repulsive_magnitude(d0, er, k_f);
  if (m == 0.0) return Vec3::Zero();
  const Vec3 d = p_cl3 - p_obs;
  const double n = d.norm();
  return m * (n > kTiny ? Vec3(d / n) : fallback_dir);
}

double ellipsoid_ratio(const Vec3& p_obs, const Vec3& a, const Vec3& b) {
  const double len = (b - a).norm();
  if (len < kTiny) return 1e300;
  return ((p_obs - a).norm() + (p_obs - b).norm()) / len;  // (3.41)
}

EllipsoidField ellipsoid_field(const Vec3& p_obs, const Vec3& a, const Vec3& b, double k_p, double er, double k_f) {
  EllipsoidField f;
  const Vec3 ab = b - a;
  const double len = ab.norm();
  f.d_min = k_p * len;         // (3.39)
  f.d_max = (k_p + er) * len;  // (3.40)
  f.cx = ellipsoid_ratio(p_obs, a, b);
  double u = len > kTiny ? (p_obs - a).dot(ab) / (len * len) : 0.0;  // (3.43) as a parameter
  u = std::clamp(u, 0.0, 1.0);
  f.p_cl3 = a + u * ab;
  if (er > 0.0 && f.cx < k_p + er) {
    f.magnitude = k_f - k_f / (1.0 + std::exp(-10.0 * (f.cx - k_p - 0.5 * er) / er));  // (3.45)
  }
  return f;
}

double ellipsoid_reach(double axis_length, double k_p, double er) {
  const double d = (k_p + er) * axis_length;
  return 0.5 * std::sqrt(std::max(0.0, d * d - axis_length * axis_length));
}

EllipsoidShape ellipsoid_shape(double axis_length, double k_p, double radius, double er_m) {
  EllipsoidShape s;
  s.k_p = k_p > 0.0 ? k_p : ellipsoid_cover_k_p(axis_length, radius);
  s.er = 2.0 * er_m / axis_length;
  s.d_min = s.k_p * axis_length;          // (3.39)
  s.d_max = (s.k_p + s.er) * axis_length;  // (3.40) = d_min + 2·er_m
  return s;
}

double er_from_speed(double ee_speed, const ErParams& p) {
  const double er = p.ve_max > 0.0 ? p.k_er * ee_speed / p.ve_max : p.er_max;  // (3.54)
  return std::clamp(er, p.er_min, p.er_max);
}

JointVec er_from_joint_velocity(const Jacobian& j_ee, const JointVec& qdot, const ErParams& p) {
  JointVec er = JointVec::Constant(p.er_min);
  const Eigen::Matrix<double, 3, kJoints> jv = j_ee.bottomRows<3>();
  const Vec3 v = jv * qdot;  // J q̇ = ṗ_e
  const double vn = v.norm();
  if (vn < kTiny) return er;
  const JointVec qdot_max = jv.transpose() * v / vn * p.ve_max;  // (3.59)
  for (int j = 0; j < kJoints; ++j) {
    if (std::abs(qdot_max[j]) < kTiny) continue;
    er[j] = std::clamp(p.k_er * std::abs(qdot[j]) / std::abs(qdot_max[j]), p.er_min, p.er_max);  // (3.57)
  }
  return er;
}

}  // namespace vf2::field
