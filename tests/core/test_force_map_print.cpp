// (3.15)–(3.22) as printed do not build H_i = Jᵀ (issue #17). The code uses Jᵀ (force_map, joint_torque);
// these tests show where the print goes wrong and that the corrected per-joint form equals Jᵀ:
//  * (3.16)'s case labels are inverted: h_j is zero when joint j does NOT move link i, not when it does;
//  * (3.20)'s lower-left block −S(Δp) moves the MOMENT into the force rows; a wrench F = [σ; f] moves to the
//    joint frame with the transposed block, [1 S(Δp); 0 1] F = [σ + Δp × f; f] (Δp from the joint's origin to
//    p_f). With the print, a pure force gives no torque at any revolute joint.
#include <catch2/catch.hpp>

#include <cstdint>

#include "vf2/core/kinematics.hpp"

using namespace vf2;

namespace {
Mat3 skew(const Vec3& v) {  // S(Δp) of (3.21): S(a) b = a × b
  Mat3 s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// Joint j's axis frame: the rotation whose column the joint turns about / slides along, and its origin, with
// L_j of (3.17)–(3.19) in that frame (robot_model.hpp: Theta about z_{k-1} at p_{k-1}, Alpha about x_k at p_k,
// B along z_{k-1}).
struct JointFrame {
  Mat3 R;
  Vec3 origin;
  Vec6 L;
};
JointFrame joint_frame(const RobotModel& m, const FrameSet& fk, int j) {
  const int k = m.joint_frame[static_cast<std::size_t>(j)];
  const JointSlot slot = m.frames[static_cast<std::size_t>(k - 1)].slot;
  JointFrame f;
  f.L.setZero();
  if (slot == JointSlot::Alpha) {
    f.R = fk[k].R;
    f.origin = fk[k].p;
    f.L[0] = 1.0;
  } else {
    f.R = fk[k - 1].R;
    f.origin = fk[k - 1].p;
    f.L[slot == JointSlot::B ? 5 : 2] = 1.0;
  }
  return f;
}

// h_j F with the given 6×6 "moving" block (the second factor of ⁱM₀ in (3.20)).
double h_times_f(const JointFrame& jf, const Eigen::Matrix<double, 6, 6>& move, const Vec6& F) {
  Eigen::Matrix<double, 6, 6> rot = Eigen::Matrix<double, 6, 6>::Zero();
  rot.topLeftCorner<3, 3>() = jf.R.transpose();
  rot.bottomRightCorner<3, 3>() = jf.R.transpose();
  return jf.L.dot(rot * move * F);
}

std::uint64_t next(std::uint64_t& s) {
  s += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = s;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
double uniform(std::uint64_t& s, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(next(s) >> 11) * 0x1.0p-53;
}
}  // namespace

TEST_CASE("(3.16)-(3.22) as printed differ from Jᵀ, corrected per joint they are Jᵀ", "[kinematics][force_map]") {
  const RobotModel m = thesis_vm6083_model();
  std::uint64_t seed = 17;
  int printed_differs = 0, revolute_checked = 0;
  for (int pose = 0; pose < 20; ++pose) {
    JointVec q;
    for (int j = 0; j < kJoints; ++j) {
      const JointSpec& js = m.joints[static_cast<std::size_t>(j)];
      q[j] = uniform(seed, js.min, js.max);
    }
    FrameSet fk;
    REQUIRE(forward_kinematics(m, q, fk) == Status::Ok);
    for (int link = 1; link <= m.frame_count; ++link) {
      const Vec3 p_f = fk[link].apply(Vec3(uniform(seed, -0.1, 0.1), uniform(seed, -0.1, 0.1), uniform(seed, -0.1, 0.1)));
      Vec6 F;
      for (int r = 0; r < 6; ++r) F[r] = uniform(seed, -10.0, 10.0);
      Vec6 pure_force = F;
      pure_force.head<3>().setZero();  // σ = 0: a force alone
      const JointVec gamma = force_map(m, fk, link, p_f) * F;               // the code: Jᵀ F
      const JointVec gamma_f = force_map(m, fk, link, p_f) * pure_force;
      for (int j = 0; j < kJoints; ++j) {
        const JointFrame jf = joint_frame(m, fk, j);
        const Vec3 dp = p_f - jf.origin;  // (3.22), from the joint's frame origin
        Eigen::Matrix<double, 6, 6> corrected = Eigen::Matrix<double, 6, 6>::Identity();
        corrected.topRightCorner<3, 3>() = skew(dp);  // [σ + Δp × f; f]
        Eigen::Matrix<double, 6, 6> printed = Eigen::Matrix<double, 6, 6>::Identity();
        printed.bottomLeftCorner<3, 3>() = -skew(dp);  // (3.20) as printed: [σ; f − Δp × σ]
        const bool moves = joint_moves_link(m, j, link);
        // (3.16) with its labels the right way round: zero iff joint j does not move link i.
        const double h = moves ? h_times_f(jf, corrected, F) : 0.0;
        CHECK(gamma[j] == Approx(h).margin(1e-9));
        if (!moves) {
          CHECK(gamma[j] == 0.0);  // exactly: as printed, (3.16) would give L_j·M F here instead
          continue;
        }
        if (jf.L[5] == 1.0) continue;  // prismatic: both blocks give f along the axis
        ++revolute_checked;
        // A pure force: the printed block leaves σ = 0 in the rows a revolute L_j reads, so no torque at all.
        CHECK(h_times_f(jf, printed, pure_force) == 0.0);
        if (std::abs(gamma_f[j]) > 1e-3) ++printed_differs;
      }
    }
  }
  // The printed form is wrong wherever the force has a lever about a revolute joint that moves the link.
  CHECK(revolute_checked > 500);
  CHECK(printed_differs > revolute_checked / 2);
}
