#include "vf2/hal/falcon_kinematics.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace vf2::hal::falcon {

const char* to_string(KinStatus s) {
  switch (s) {
    case KinStatus::Ok: return "ok";
    case KinStatus::NonFinite: return "non-finite input";
    case KinStatus::Unreachable: return "position not reachable by the delta mechanism";
    case KinStatus::Singular: return "singular Jacobian";
    case KinStatus::NotConverged: return "forward kinematics did not converge";
    case KinStatus::OutOfRange: return "angle outside the encoder range";
  }
  return "unknown";
}

double encoder_to_angle(std::int32_t count) {
  return (static_cast<double>(count) * kArmDegPerCount + kAngleAtZeroCountDeg) * kDegToRad;
}

double angle_to_encoder_exact(double theta1) { return (theta1 / kDegToRad - kAngleAtZeroCountDeg) / kArmDegPerCount; }

KinStatus angle_to_encoder(double theta1, std::int16_t& count) {
  if (!std::isfinite(theta1)) return KinStatus::NonFinite;
  const double exact = std::round(angle_to_encoder_exact(theta1));
  if (exact < -32768.0 || exact > 32767.0) return KinStatus::OutOfRange;
  count = static_cast<std::int16_t>(exact);
  return KinStatus::Ok;
}

namespace {

struct LegPoint {
  double u, v, w;
};

// [u v w]ᵀ = Rz(φ)ᵀ p − (r, s, 0): the point in leg i's frame.
LegPoint to_leg(const Vec3& p, double phi, const DeltaGeometry& g) {
  const double cp = std::cos(phi);
  const double sp = std::sin(phi);
  return {cp * p.x() + sp * p.y() - g.r, -sp * p.x() + cp * p.y() - g.s, p.z()};
}

KinStatus solve_leg(const LegPoint& q, const DeltaGeometry& g, LegAngles& out) {
  // v-component of E − K is b·cos θ3 (the knee has v = 0).
  const double cos3 = (q.v + g.f) / g.b;
  if (!(cos3 >= -1.0 && cos3 <= 1.0)) return KinStatus::Unreachable;
  const double theta3 = std::acos(cos3);
  const double L = g.d + g.e + g.b * std::sin(theta3);
  // Knee on the circle of radius a about the motor axis, at distance L from Q = (u + c, w):
  // a² + ρ² − 2aρ·cos(θ1 − α) = L² (law of cosines), α = atan2(w, u + c).
  const double qx = q.u + g.c;
  const double qz = q.w;
  const double rho = std::hypot(qx, qz);
  if (!(rho > 0.0)) return KinStatus::Unreachable;
  const double cos_gap = (g.a * g.a + rho * rho - L * L) / (2.0 * g.a * rho);
  if (!(cos_gap >= -1.0 && cos_gap <= 1.0)) return KinStatus::Unreachable;
  // The Falcon assembles in the "elbow" branch θ1 = α − acos(·) (knee on the far side of Q).
  const double theta1 = std::atan2(qz, qx) - std::acos(cos_gap);
  const double theta2 = std::atan2(qz - g.a * std::sin(theta1), qx - g.a * std::cos(theta1));
  out = LegAngles{theta1, theta2, theta3};
  return KinStatus::Ok;
}

}  // namespace

KinStatus inverse_kinematics(const Vec3& p_kin, Vec3& theta1, std::array<LegAngles, 3>* legs, const DeltaGeometry& g) {
  if (!p_kin.allFinite()) return KinStatus::NonFinite;
  std::array<LegAngles, 3> angles{};
  for (std::size_t i = 0; i < 3; ++i) {
    const KinStatus s = solve_leg(to_leg(p_kin, g.phi[i], g), g, angles[i]);
    if (s != KinStatus::Ok) return s;
  }
  for (std::size_t i = 0; i < 3; ++i) theta1[static_cast<Eigen::Index>(i)] = angles[i].theta1;
  if (legs != nullptr) *legs = angles;
  return KinStatus::Ok;
}

// Leg i's closure constraint with θ2 eliminated:
//   g_i(p, θ1) = (u + c − a cos θ1)² + (w − a sin θ1)² − L(v)² = 0,  L(v) = d + e + √(b² − (v + f)²).
// Implicit differentiation: ∂θ1/∂p = −(∂g/∂[u v w] · ∂[u v w]/∂p) / (∂g/∂θ1), with
//   ∂g/∂u = 2L cos θ2,  ∂g/∂w = 2L sin θ2,  ∂g/∂v = −2L·dL/dv = 2L cos θ3 / sin θ3,
//   ∂g/∂θ1 = 2a[(u + c) sin θ1 − w cos θ1] = 2aL sin(θ1 − θ2),
// so row i = −[cos θ2 sin θ3, cos θ3, sin θ2 sin θ3] · Rz(φ_i)ᵀ / (a sin θ3 sin(θ1 − θ2)).
// (The published libnifalcon form has sin θ2·sin θ2 in the z column, which is the known error.)
KinStatus angle_jacobian(const Vec3& p_kin, Mat3& dtheta_dp, const DeltaGeometry& g) {
  Vec3 theta1;
  std::array<LegAngles, 3> legs{};
  const KinStatus s = inverse_kinematics(p_kin, theta1, &legs, g);
  if (s != KinStatus::Ok) return s;
  for (std::size_t i = 0; i < 3; ++i) {
    const LegAngles& l = legs[i];
    const double s3 = std::sin(l.theta3);
    const double den = g.a * s3 * std::sin(l.theta1 - l.theta2);
    if (!(std::abs(den) > 1e-9)) return KinStatus::Singular;
    const double du = std::cos(l.theta2) * s3;
    const double dv = std::cos(l.theta3);
    const double dw = std::sin(l.theta2) * s3;
    const double cp = std::cos(g.phi[i]);
    const double sp = std::sin(g.phi[i]);
    const auto row = static_cast<Eigen::Index>(i);
    // ∂u/∂p = (cos φ, sin φ, 0), ∂v/∂p = (−sin φ, cos φ, 0), ∂w/∂p = (0, 0, 1).
    dtheta_dp(row, 0) = -(du * cp - dv * sp) / den;
    dtheta_dp(row, 1) = -(du * sp + dv * cp) / den;
    dtheta_dp(row, 2) = -dw / den;
  }
  return KinStatus::Ok;
}

KinStatus jacobian(const Vec3& p_kin, Mat3& dp_dtheta, const DeltaGeometry& g) {
  Mat3 jt;
  const KinStatus s = angle_jacobian(p_kin, jt, g);
  if (s != KinStatus::Ok) return s;
  bool invertible = false;
  double det = 0.0;
  jt.computeInverseAndDetWithCheck(dp_dtheta, det, invertible, 1e-12);
  if (!invertible || !dp_dtheta.allFinite()) return KinStatus::Singular;
  return KinStatus::Ok;
}

FkResult forward_kinematics(const Vec3& theta1, const Vec3& seed, Vec3& p_kin, const DeltaGeometry& g) {
  FkResult res;
  if (!theta1.allFinite() || !seed.allFinite()) {
    res.status = KinStatus::NonFinite;
    return res;
  }
  Vec3 p = seed;
  Vec3 th;
  KinStatus s = inverse_kinematics(p, th, nullptr, g);
  if (s != KinStatus::Ok) {
    // A seed outside the workspace (first call, or after a jump): restart from the device origin.
    p = kDeviceOriginInKinematic;
    s = inverse_kinematics(p, th, nullptr, g);
    if (s != KinStatus::Ok) { res.status = s; return res; }
  }
  Vec3 err = theta1 - th;
  double residual = err.cwiseAbs().maxCoeff();
  for (int it = 0; it < kFkMaxIterations && residual > kFkToleranceRad; ++it) {
    res.iterations = it + 1;
    Mat3 J;
    s = jacobian(p, J, g);
    if (s != KinStatus::Ok) { res.status = s; return res; }
    const Vec3 step = J * err;  // Newton: Δp = (∂θ/∂p)⁻¹ Δθ
    // Backtrack (bounded) if the full step leaves the workspace or does not reduce the residual.
    double scale = 1.0;
    bool accepted = false;
    for (int half = 0; half < 12 && !accepted; ++half, scale *= 0.5) {
      const Vec3 trial = p + scale * step;
      Vec3 th_trial;
      if (inverse_kinematics(trial, th_trial, nullptr, g) != KinStatus::Ok) continue;
      const Vec3 err_trial = theta1 - th_trial;
      const double r_trial = err_trial.cwiseAbs().maxCoeff();
      if (r_trial < residual || half == 11) {
        p = trial;
        err = err_trial;
        residual = r_trial;
        accepted = true;
      }
    }
    if (!accepted) break;
  }
  res.residual_rad = residual;
  // 1e-9 rad ≈ 0.06 nm at the 60 mm arm: anything above means Newton stalled.
  if (!(residual <= 1e-9)) { res.status = KinStatus::NotConverged; return res; }
  p_kin = p;
  return res;
}

KinStatus force_to_joint_torque(const Vec3& p_kin, const Vec3& force, Vec3& torque, const DeltaGeometry& g) {
  if (!force.allFinite()) return KinStatus::NonFinite;
  Mat3 J;
  const KinStatus s = jacobian(p_kin, J, g);
  if (s != KinStatus::Ok) return s;
  torque = J.transpose() * force;  // virtual work: τ·δθ = F·δp, δp = J δθ
  return KinStatus::Ok;
}

KinStatus joint_torque_to_force(const Vec3& p_kin, const Vec3& torque, Vec3& force, const DeltaGeometry& g) {
  if (!torque.allFinite()) return KinStatus::NonFinite;
  Mat3 jt;
  const KinStatus s = angle_jacobian(p_kin, jt, g);
  if (s != KinStatus::Ok) return s;
  force = jt.transpose() * torque;  // F = (∂θ/∂p)ᵀ τ
  return KinStatus::Ok;
}

std::array<std::int16_t, 3> torque_to_motor_commands(const Vec3& torque, bool* saturated) {
  std::array<std::int16_t, 3> out{0, 0, 0};
  if (saturated != nullptr) *saturated = false;
  if (!torque.allFinite()) return out;  // safe: no force
  Vec3 raw = kMotorCommandSign * kMotorCommandPerNm * torque;
  const double peak = raw.cwiseAbs().maxCoeff();
  const auto limit = static_cast<double>(kMotorCommandMax);
  if (peak > limit) {
    raw *= limit / peak;  // keep the ratio between motors, hence the force direction
    if (saturated != nullptr) *saturated = true;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const double v = std::clamp(std::round(raw[static_cast<Eigen::Index>(i)]), -limit, limit);
    out[i] = static_cast<std::int16_t>(v);
  }
  return out;
}

Vec3 motor_commands_to_torque(const std::array<std::int16_t, 3>& commands) {
  Vec3 t;
  for (std::size_t i = 0; i < 3; ++i)
    t[static_cast<Eigen::Index>(i)] = kMotorCommandSign * static_cast<double>(commands[i]) / kMotorCommandPerNm;
  return t;
}

}  // namespace vf2::hal::falcon
