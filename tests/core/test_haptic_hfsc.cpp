// HFSC (§5.4, Fig. 5.22b).
#include <catch2/catch.hpp>

#include "vf2/core/haptic/hfsc.hpp"

using namespace vf2;
using namespace vf2::haptic;

TEST_CASE("haptic: HFSC adds nothing while the end-effector is slower than v_a", "[haptic][hfsc]") {
  HfscParams p;
  p.path_width_m = 0.04;
  p.xhm.G_x = 1.0;
  const double F = 0.3 * kKgfToN;
  // k_pw = 2.3/(2π·0.3) mm/(kgf·m/s) (human_factors.hpp): (0.04 − 0.00227)/(0.1958 + 4·0.00122019·0.3) = 0.19127
  const double v_a = xhm_speed(p.xhm, 0.04, F);
  CHECK(v_a == Approx(0.19127).epsilon(1e-3));
  const HfscResult r = hfsc_force(p, F, Vec3{0.9 * v_a, 0, 0}, 1.0, Mat3::Identity());
  CHECK_FALSE(r.active);
  CHECK(r.force_device.isZero(0.0));
  CHECK(r.allowed_speed == Approx(v_a));
}

TEST_CASE("haptic: F_hf = k_hf (G_h‖ṗ_e‖ − G_h v_a) against the cursor's motion", "[haptic][hfsc]") {
  HfscParams p;
  p.k_hf_N_per_mps = 60.0;
  p.path_width_m = 0.04;
  const double F = 0.3 * kKgfToN;
  const double v_a = xhm_speed(p.xhm, 0.04, F);
  // G_h = 1 (k_sc = 1): excess 0.05 m/s → 3 N against the motion (+x)
  HfscResult r = hfsc_force(p, F, Vec3{v_a + 0.05, 0, 0}, 1.0, Mat3::Identity());
  CHECK(r.active);
  CHECK(r.force_device.isApprox(Vec3{-3.0, 0, 0}, 1e-9));
  // k_sc = 25: the excess is brought to the hand by G_h = 0.04 → 0.12 N
  r = hfsc_force(p, F, Vec3{v_a + 0.05, 0, 0}, 25.0, Mat3::Identity());
  CHECK(r.force_device.norm() == Approx(0.12));
  // The motion is brought to the device frame: world +y = device +x here.
  const Mat3 R = Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()).toRotationMatrix();
  r = hfsc_force(p, F, Vec3{0, v_a + 0.05, 0}, 1.0, R);
  CHECK(r.force_device.isApprox(Vec3{-3.0, 0, 0}, 1e-9));
  // Bounded by its own maximum (the device limits still follow)
  r = hfsc_force(p, F, Vec3{v_a + 100.0, 0, 0}, 1.0, Mat3::Identity());
  CHECK(r.force_device.norm() == Approx(p.max_force_N));
  // Disabled: nothing
  p.enabled = false;
  CHECK(hfsc_force(p, F, Vec3{v_a + 0.1, 0, 0}, 1.0, Mat3::Identity()).force_device.isZero(0.0));
}

TEST_CASE("haptic: a larger felt force lowers v_a, so HFSC starts earlier", "[haptic][hfsc]") {
  HfscParams p;
  // (0.04 − 0.00227)/(0.1958 + 4·0.00122019·F): v_a(0.1 kgf) = 0.19222, v_a(0.7 kgf) = 0.18939
  const Vec3 v{0.191, 0, 0};
  CHECK_FALSE(hfsc_force(p, 0.1 * kKgfToN, v, 1.0, Mat3::Identity()).active);
  CHECK(hfsc_force(p, 0.7 * kKgfToN, v, 1.0, Mat3::Identity()).active);
}
