#pragma once
// Fixed-size types shared by the whole core. SI units everywhere: m, rad, N, N·m, s.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace vf2 {

inline constexpr int kJoints = 7;      // 6 revolute joints of the VM-6083 + the blast stream (J7)
inline constexpr int kMaxFrames = 16;  // chain capacity; the thesis model uses 13 (Table 3.1)

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using JointVec = Eigen::Matrix<double, kJoints, 1>;
using Jacobian = Eigen::Matrix<double, 6, kJoints>;     // rows [ω; v], moment first like F = [σ; f] (3.11)
using ForceMap = Eigen::Matrix<double, kJoints, 6>;     // H_i(q, p_f) of (3.14): Γ = H_i F
// A point of the obstacle map, metres in the robot base frame. float: a 10 M-point bridge scan in
// 120 MB, and 0.1 µm resolution over a 10 m scene, far below the scanner's own noise.
using MapPoint = Eigen::Vector3f;

// A rigid transform kept as rotation + translation (cheaper and clearer than a 4×4 in the hot path).
struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  [[nodiscard]] Vec3 apply(const Vec3& local) const { return R * local + p; }
  [[nodiscard]] Pose operator*(const Pose& o) const { return Pose{R * o.R, R * o.p + p}; }
};

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kMmToM = 1e-3;
inline constexpr double kKgfToN = 9.80665;

// Result codes of the hot path (errors are values, never exceptions).
enum class Status : std::uint8_t {
  Ok = 0,
  NonFiniteInput,   // a NaN/Inf reached an input: refused, state held
  NonFiniteState,   // the computation produced a NaN/Inf: refused, state held
  InvalidArgument,  // an index or size outside what was configured
  CapacityExceeded, // more items than the capacity fixed at init
};

[[nodiscard]] constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::NonFiniteInput: return "non-finite input";
    case Status::NonFiniteState: return "non-finite state";
    case Status::InvalidArgument: return "invalid argument";
    case Status::CapacityExceeded: return "capacity exceeded";
  }
  return "unknown";
}

template <typename Derived>
[[nodiscard]] bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

}  // namespace vf2
