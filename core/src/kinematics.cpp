#include "vf2/core/kinematics.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

namespace vf2 {

namespace {
double joint_value(const FrameSpec& f, const JointVec& q) {
  return f.joint >= 0 ? f.sign * q[f.joint] : 0.0;
}

// (3.2)–(3.3) from the cos/sin of θ and α.
Pose transform_from(double ct, double st, double ca, double sa, double a, double b) {
  Pose t;
  // (3.2): Rz(θ)·Rx(α)
  t.R << ct, -ca * st, sa * st,
         st, ca * ct, -sa * ct,
         0.0, sa, ca;
  // (3.3)
  t.p = Vec3(a * ct, a * st, b);
  return t;
}

// The cached value stands for the angle only while the angle has exactly the bits it was taken of
// (bit equality, so −0 and +0, whose sines differ in sign, are told apart).
bool same_bits(double x, double y) { return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y); }

// frame_transform with the constant angle's cos/sin from the model's cache: same bits as frame_transform.
Pose frame_transform_cached(const FrameSpec& f, const FrameTrig& c, const JointVec& q) {
  double theta = f.theta;
  double alpha = f.alpha;
  double b = f.b;
  const double v = joint_value(f, q);
  switch (f.slot) {
    case JointSlot::Theta: theta += v; break;
    case JointSlot::Alpha: alpha += v; break;
    case JointSlot::B: b += v; break;
    case JointSlot::None: break;
  }
  const bool theta_cached = c.valid && f.slot != JointSlot::Theta && same_bits(c.theta, theta);
  const bool alpha_cached = c.valid && f.slot != JointSlot::Alpha && same_bits(c.alpha, alpha);
  const double ct = theta_cached ? c.cos_theta : std::cos(theta);
  const double st = theta_cached ? c.sin_theta : std::sin(theta);
  const double ca = alpha_cached ? c.cos_alpha : std::cos(alpha);
  const double sa = alpha_cached ? c.sin_alpha : std::sin(alpha);
  return transform_from(ct, st, ca, sa, f.a, b);
}
}  // namespace

Pose frame_transform(const FrameSpec& f, const JointVec& q) {
  return frame_transform_cached(f, FrameTrig{}, q);  // no cache: cos/sin of both angles computed afresh
}

Status forward_kinematics(const RobotModel& m, const JointVec& q, FrameSet& out) {
  if (!q.allFinite()) return Status::NonFiniteInput;
  if (m.frame_count < 1 || m.frame_count > kMaxFrames) return Status::InvalidArgument;
  out.frames[0] = m.base;
  for (int i = 1; i <= m.frame_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out.frames[k] = out.frames[k - 1] * frame_transform_cached(m.frames[k - 1], m.trig[k - 1], q);  // (3.4)
  }
  out.count = m.frame_count;
  return Status::Ok;
}

bool joint_moves_link(const RobotModel& m, int joint, int link) {
  return m.joint_frame[static_cast<std::size_t>(joint)] <= link;
}

Jacobian point_jacobian(const RobotModel& m, const FrameSet& fk, int link, const Vec3& p) {
  Jacobian J = Jacobian::Zero();
  for (int j = 0; j < kJoints; ++j) {
    const int k = m.joint_frame[static_cast<std::size_t>(j)];
    if (k < 1 || k > link) continue;  // (3.16): zero row of H_i for joints that do not move link i
    const FrameSpec& f = m.frames[static_cast<std::size_t>(k - 1)];
    const Pose& prev = fk[k - 1];
    const Pose& self = fk[k];
    switch (f.slot) {
      case JointSlot::Theta: {
        const Vec3 axis = f.sign * prev.R.col(2);
        J.block<3, 1>(0, j) = axis;
        J.block<3, 1>(3, j) = axis.cross(p - prev.p);
        break;
      }
      case JointSlot::Alpha: {
        const Vec3 axis = f.sign * self.R.col(0);  // Rx leaves x unchanged: x_i is the axis
        J.block<3, 1>(0, j) = axis;
        J.block<3, 1>(3, j) = axis.cross(p - self.p);
        break;
      }
      case JointSlot::B:
        J.block<3, 1>(3, j) = f.sign * prev.R.col(2);
        break;
      case JointSlot::None: break;
    }
  }
  return J;
}

JointVec joint_torque(const RobotModel& m, const FrameSet& fk, int link, const Vec3& p_f, const Vec6& F) {
  return point_jacobian(m, fk, link, p_f).transpose() * F;
}

}  // namespace vf2
