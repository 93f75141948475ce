#pragma once
// Kinematics of the Novint Falcon's delta mechanism, shared by the driver (encoders → position,
// force → motor commands) and by MockFalcon (position → encoders, motor commands → force).
//
// Frames
//  * Kinematic frame K: origin at the centre of the three motor axes, x to the operator's right,
//    y up, z out of the device toward the operator (right-handed). Leg i sits at angle φ_i about z.
//  * Device frame D (what HapticDevice publishes): K translated by kDeviceOriginInKinematic, so the
//    grip's mid-workspace point is the origin; same axes, so forces are identical in K and D.
//
// One leg, in its own frame (u radial, v along the motor axis, w = z):
//    [u v w]ᵀ = Rz(φ_i)ᵀ·p − (r, s, 0)
//  knee        K = (a·cos θ1, 0, a·sin θ1)                 (θ1: motor/arm angle, the joint we drive)
//  effector    E = (u + c, v + f, w)                       (the parallelogram's far joint)
//  E − K       = (L·cos θ2, b·cos θ3, L·sin θ2),  L = d + e + b·sin θ3
// so θ3 follows from v alone, θ1 from a circle–circle intersection in the u–w plane, and
// θ2 from the remaining direction: inverse kinematics is closed form; forward kinematics is
// Newton's method on the inverse, seeded from the last position.
#include <array>
#include <cstdint>

#include "vf2/core/types.hpp"

namespace vf2::hal::falcon {

struct DeltaGeometry {
  double a = 0.060;     // m, upper arm: motor axis → knee
  double b = 0.1025;    // m, parallelogram (lower arm) length
  double c = 0.01443;   // m, effector joint offset along u
  double d = 0.01125;   // m, knee-side joint offset across the parallelogram
  double e = 0.01125;   // m, effector-side joint offset across the parallelogram
  double f = -0.025;    // m, effector joint offset along v
  double r = 0.0400;    // m, radial position of the motor axes
  double s = -0.02309;  // m, tangential offset of the motor axes
  std::array<double, 3> phi = {105.0 * kDegToRad, -15.0 * kDegToRad, -135.0 * kDegToRad};  // leg angles
};
inline constexpr DeltaGeometry kFalconGeometry{};

// Device-frame origin in the kinematic frame. Chosen as the centre of the largest cube the model
// reaches with margin from its singularities (see README): ±40 mm around it is fully reachable
// with every |sin(θ1−θ2)| and sin θ3 ≥ 0.3.
inline const Vec3 kDeviceOriginInKinematic{0.0, 0.0, 0.112};
inline constexpr double kWorkspaceHalfSide = 0.040;  // m, verified cube around the device origin

// Encoders: 1280 counts per motor revolution; cable drum 0.01425 m on the motor, 0.110 m on the arm.
inline constexpr double kCountsPerMotorRev = 1280.0;
inline constexpr double kMotorDrumDiameter = 0.01425;  // m
inline constexpr double kArmDrumDiameter = 0.110;      // m
inline constexpr double kAngleAtZeroCountDeg = 35.0;
// θ = count·(π·0.01425/1280)/(π·0.110/360) + 35°  →  degrees of arm per encoder count.
inline constexpr double kArmDegPerCount =
    (kPi * kMotorDrumDiameter / kCountsPerMotorRev) / (kPi * kArmDrumDiameter / 360.0);

// Motor command = kMotorCommandSign · torque[N·m] · 10000, clamped to int16 (firmware units).
// The sign is the libnifalcon convention (a positive command pulls θ1 down); check it on site.
inline constexpr double kMotorCommandPerNm = 10000.0;
inline constexpr double kMotorCommandSign = -1.0;
inline constexpr std::int32_t kMotorCommandMax = 32767;

enum class KinStatus : std::uint8_t {
  Ok = 0,
  NonFinite,     // NaN/Inf in the input
  Unreachable,   // a leg cannot reach the point (acos argument outside [−1, 1])
  Singular,      // the Jacobian is (nearly) singular at this point
  NotConverged,  // forward kinematics did not converge within its iteration bound
  OutOfRange,    // an angle/count outside the encoder's int16 range
};
[[nodiscard]] const char* to_string(KinStatus s);

struct LegAngles {
  double theta1 = 0.0;  // rad, arm (motor) angle
  double theta2 = 0.0;  // rad, parallelogram direction in the u–w plane
  double theta3 = 0.0;  // rad, parallelogram angle from the motor axis direction v
};

[[nodiscard]] inline Vec3 device_to_kinematic(const Vec3& p_device) { return p_device + kDeviceOriginInKinematic; }
[[nodiscard]] inline Vec3 kinematic_to_device(const Vec3& p_kin) { return p_kin - kDeviceOriginInKinematic; }

// Encoder count ↔ arm angle θ1 (rad).
[[nodiscard]] double encoder_to_angle(std::int32_t count);
[[nodiscard]] double angle_to_encoder_exact(double theta1);  // real-valued count
// Nearest count; OutOfRange if it does not fit int16.
[[nodiscard]] KinStatus angle_to_encoder(double theta1, std::int16_t& count);

// Closed-form inverse kinematics (kinematic frame). `legs` (optional) receives θ1, θ2, θ3 per leg.
[[nodiscard]] KinStatus inverse_kinematics(const Vec3& p_kin, Vec3& theta1, std::array<LegAngles, 3>* legs = nullptr,
                                           const DeltaGeometry& g = kFalconGeometry);

// ∂θ1/∂p (row i = leg i), derived from the leg's closure constraint (see .cpp), and its inverse
// ∂p/∂θ1 — the Jacobian J with ṗ = J·θ̇1 and τ = Jᵀ·F.
[[nodiscard]] KinStatus angle_jacobian(const Vec3& p_kin, Mat3& dtheta_dp, const DeltaGeometry& g = kFalconGeometry);
[[nodiscard]] KinStatus jacobian(const Vec3& p_kin, Mat3& dp_dtheta, const DeltaGeometry& g = kFalconGeometry);

struct FkResult {
  KinStatus status = KinStatus::Ok;
  int iterations = 0;
  double residual_rad = 0.0;  // max |θ1(p) − θ1_measured| at the returned point
};
inline constexpr int kFkMaxIterations = 40;
inline constexpr double kFkToleranceRad = 1e-12;
// Newton on the inverse kinematics from `seed` (kinematic frame). On failure `p_kin` keeps `seed`.
[[nodiscard]] FkResult forward_kinematics(const Vec3& theta1, const Vec3& seed, Vec3& p_kin,
                                          const DeltaGeometry& g = kFalconGeometry);

// Cartesian force (N, any frame with the device axes) at p → arm torques τ = Jᵀ F (N·m).
[[nodiscard]] KinStatus force_to_joint_torque(const Vec3& p_kin, const Vec3& force, Vec3& torque,
                                              const DeltaGeometry& g = kFalconGeometry);
// Arm torques at p → the Cartesian force they exert on the grip, F = (∂θ/∂p)ᵀ τ.
[[nodiscard]] KinStatus joint_torque_to_force(const Vec3& p_kin, const Vec3& torque, Vec3& force,
                                              const DeltaGeometry& g = kFalconGeometry);

// Torque → int16 motor commands. If any command would exceed the int16 range, all three are
// scaled by the same factor first so the force direction is kept; `saturated` reports it.
[[nodiscard]] std::array<std::int16_t, 3> torque_to_motor_commands(const Vec3& torque, bool* saturated = nullptr);
[[nodiscard]] Vec3 motor_commands_to_torque(const std::array<std::int16_t, 3>& commands);

}  // namespace vf2::hal::falcon
