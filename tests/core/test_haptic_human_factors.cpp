// Chapter 5: IP (5.1)–(5.4), σ (5.12), control scales (5.5)–(5.11), steering/XHM (5.13)–(5.24), App. C.
#include <catch2/catch.hpp>

#include <cmath>

#include "vf2/core/haptic/human_factors.hpp"

using namespace vf2;
using namespace vf2::haptic;

TEST_CASE("haptic: Appendix C: φ/2σ = 2 gives φ = 0.9544 and IP = 0.9544·speed/σ", "[haptic][hf]") {
  // (C.8): 0.9772 − (1 − 0.9772) = 0.9544 from the 4-digit table; exact erf(√2) = 0.954500.
  CHECK(two_sided_probability_z(2.0) == Approx(0.9544).margin(1e-4));
  CHECK(two_sided_probability_z(2.0) == Approx(0.9544997361).epsilon(1e-9));
  const double sigma = 0.005, width = 4 * sigma, speed = 0.1;
  CHECK(two_sided_probability(width, sigma) == Approx(two_sided_probability_z(2.0)));
  // 0.9544 is the 4-digit table's rounding of 0.95450: agreement to 2e-4 relative.
  CHECK(index_of_performance(speed, width, sigma) == Approx(0.9544 * speed / sigma).epsilon(2e-4));
  CHECK(index_of_performance(speed, width, sigma) == Approx(0.9544997361036416 * speed / sigma).epsilon(1e-12));
}

TEST_CASE("haptic: (5.2) matches Table C.1 cumulative values at several z", "[haptic][hf]") {
  // two-sided = 2·Φ(z) − 1 with Φ from Table C.1
  CHECK(two_sided_probability_z(1.0) == Approx(2 * 0.8413 - 1).margin(1e-4));
  CHECK(two_sided_probability_z(1.96) == Approx(2 * 0.9750 - 1).margin(1e-4));
  CHECK(two_sided_probability_z(0.5) == Approx(2 * 0.6915 - 1).margin(1e-4));
  CHECK(two_sided_probability_z(3.0) == Approx(2 * 0.9987 - 1).margin(1e-4));
  CHECK(two_sided_probability_z(0.0) == 0.0);
  CHECK(pointing_accuracy(0.04, 0.01) == Approx(0.9544997361 / 0.01));  // (5.3)
}

TEST_CASE("haptic: (5.12) σ of r_a about r_b on a circular track", "[haptic][hf]") {
  CircularTrackSigma s(0.375);
  // r_a = r_b ± 0.01 alternately → σ = 0.01; one in four outside a 15 mm track? no: all |e| = 10 mm < 7.5? no
  for (int i = 0; i < 100; ++i) s.add(0.375 + (i % 2 ? 0.01 : -0.01), 0.2, 0.03);
  CHECK(s.sigma() == Approx(0.01));
  CHECK(s.mean_speed() == Approx(0.2));
  CHECK(s.fraction_inside() == Approx(1.0));  // |e| = 10 mm < 15 mm
  // points in a tilted plane: distance measured in the plane
  CircularTrackSigma t(0.375);
  const Vec3 centre{1, 2, 3};
  const Vec3 normal = Vec3{1, 1, 0}.normalized();
  const Vec3 in_plane = Vec3{-1, 1, 0}.normalized();
  t.add_point(centre + 0.385 * in_plane + 0.2 * normal, centre, normal);
  t.add_point(centre + 0.365 * Vec3::UnitZ(), centre, normal);
  CHECK(t.sigma() == Approx(0.01));
}

TEST_CASE("haptic: (5.7) G_e reproduces the thesis's 0.185, 0.102, 0.070, 0.054 at 2, 4, 6, 8 m", "[haptic][hf]") {
  const double fov = 40 * kDegToRad, scn = 13 * 0.0254;  // 13-inch diagonal = 0.3302 m
  CHECK(scn == Approx(0.3302));
  CHECK(display_scale(2, fov, scn) == Approx(0.185).margin(5e-4));
  CHECK(display_scale(4, fov, scn) == Approx(0.102).margin(5e-4));
  CHECK(display_scale(6, fov, scn) == Approx(0.070).margin(5e-4));
  CHECK(display_scale(8, fov, scn) == Approx(0.054).margin(5e-4));
  CHECK(object_plane_size(2, fov, scn) == Approx(2 * 2 * std::tan(20 * kDegToRad) + 0.3302));  // (5.5)
  CHECK(display_scale(2, fov, scn) < 1.0);  // (5.8)
}

TEST_CASE("haptic: (5.10)/(5.11) G_h and G_x — the thesis's G_x = 1.75", "[haptic][hf]") {
  const double fov = 40 * kDegToRad, scn = 0.3302;
  CHECK(movement_scale(25) == Approx(0.04));
  CHECK(movement_scale(43.5) == Approx(0.023).margin(5e-4));  // §5.2.2's G_h list
  CHECK(movement_scale(11.1) == Approx(0.09).margin(5e-4));
  // (5.11) at d_v = 3 m, k_sc = 25: 25·0.3302/(6·tan 20° + 0.3302) = 25·0.13134 = 3.2836.
  CHECK(control_scale(3, fov, scn, 25) == Approx(3.2836).epsilon(1e-4));
  // The thesis states 1.75 for 3 m (§5.4.2). (5.11) gives that only with the G_e of 6 m (0.0703),
  // 25·0.0703 = 1.757: recorded as a discrepancy of the thesis (core/README-haptic.md).
  CHECK(control_scale(6, fov, scn, 25) == Approx(1.75).margin(0.01));
  CHECK(control_scale(3, fov, scn, 25) == Approx(display_scale(3, fov, scn) / movement_scale(25)));
}

TEST_CASE("haptic: (5.13)/(5.21)/(5.22) movement time and speed with the accuracy term", "[haptic][hf]") {
  // a = 0.4453, b = 0.1958 (B.2); s = 159.6 mm, φ = 12.7 mm, G_x = 1, σ = 0 → (B.1)
  CHECK(steering_movement_time(0.4453, 0.1958, 159.6, 1, 12.7, 4, 0) == Approx(0.4453 + 0.1958 * 159.6 / 12.7));
  // with σ = 1 mm, Z = 4: effective width 8.7 mm
  CHECK(steering_movement_time(0.4453, 0.1958, 159.6, 1, 12.7, 4, 1) == Approx(0.4453 + 0.1958 * 159.6 / 8.7));
  CHECK(fitts_movement_time(0.1, 0.2, 0.3, 2, 0.05, 4, 0.005) == Approx(0.1 + 0.2 * std::log2(0.3 / (2 * 0.03) + 1)));
  // (5.22) v_a = s/(MT − a)
  const double mt = steering_movement_time(0.4453, 0.1958, 0.1596, 1.75, 0.04, 4, 0.002);
  CHECK(steering_speed(0.1958, 1.75, 0.04, 4, 0.002) == Approx(0.1596 / (mt - 0.4453)));
}

TEST_CASE("haptic: (5.17) → (5.20): r = 0.3 m turns 2.3 mm/(kgf·rad/s) into 0.00767 m/(kgf·m/s)", "[haptic][hf]") {
  // σ[mm] = 2.3 F ω + 0.5675 with ω = v/r → σ[m] = (2.3/0.3)·1e-3 F v + 0.0005675
  CHECK(k_pw_from_angular(2.3, 0.3) * 1e-3 == Approx(0.00767).margin(1e-5));
  CHECK(k_pw_from_angular(2.3, 0.3) * 1e-3 == Approx(kThesisPrintedKPw).margin(1e-5));
  XhmParams x;
  x.k_pw_s_per_N = kThesisPrintedKPw / kKgfToN;
  // (5.19) hand value: F = 0.5 kgf, v = 0.1 m/s → 0.00767·0.05 + 0.0005675 = 0.0009510 m
  CHECK(xhm_sigma(x, 0.5 * kKgfToN, 0.1) == Approx(0.000951).epsilon(1e-4));
}

TEST_CASE("haptic: (5.24) reproduced from (5.23) with the thesis's numbers", "[haptic][hf]") {
  XhmParams x;  // Z_ac = 4, σ0 = 0.5675 mm, b = 0.1958, G_x = 1
  x.k_pw_s_per_N = kThesisPrintedKPw / kKgfToN;  // k_pw = 0.00767 as printed in (5.20)
  // Z σ0 = 0.00227 ≈ 0.0023, Z k_pw = 0.03068 ≈ 0.0306 (per kgf)
  CHECK(x.Z_ac * x.sigma0_m == Approx(0.0023).margin(5e-5));
  CHECK(x.Z_ac * x.k_pw_s_per_N * kKgfToN == Approx(0.0306).margin(1e-4));
  for (double phi : {0.0127, 0.02, 0.04, 0.08}) {
    for (double F_kgf : {0.0, 0.2, 0.5, 0.7}) {
      const double printed = (phi - 0.0023) / (0.1958 + 0.0306 * F_kgf);  // (5.24)
      CHECK(xhm_speed(x, phi, F_kgf * kKgfToN) == Approx(printed).epsilon(0.01));
    }
  }
  // Hand value: φ = 12.7 mm (Fig. 5.21), F = 0.5 kgf → (0.0127 − 0.00227)/(0.1958 + 0.01534) = 0.04940 m/s
  CHECK(xhm_speed(x, 0.0127, 0.5 * kKgfToN) == Approx(0.04940).epsilon(1e-3));
  // Speed falls with force and is zero when the width cannot hold Z σ0 (Fig. 5.21)
  CHECK(xhm_speed(x, 0.0127, 6.0) < xhm_speed(x, 0.0127, 1.0));
  CHECK(xhm_speed(x, 0.002, 1.0) == 0.0);
  // (5.23) is (5.22) with σ from (5.19) evaluated at its own speed: a fixed point.
  const double v = xhm_speed(x, 0.04, 3.0);
  CHECK(steering_speed(x.b_s, x.G_x, 0.04, x.Z_ac, xhm_sigma(x, 3.0, v)) == Approx(v));
}

TEST_CASE("haptic: (5.20) with (5.17)'s 2.3 per rev/s (Table 5.4): the default k_pw is 2π smaller than printed",
          "[haptic][hf][issue17]") {
  // Table 5.4's speeds are 15.6/51.4/87 RPM; its OLS fit gives 2.18 per rev/s (test_haptic_calibration.cpp).
  // Per linear speed on the r = 0.3 m circle: v = 2π r f → k_pw = 2.3/(2π·0.3) = 1.22019 mm/(kgf·m/s).
  CHECK(k_pw_from_revolutions(2.3, 0.3) == Approx(1.2201878).epsilon(1e-7));
  CHECK(kDefaultKPw == Approx(0.0012201878).epsilon(1e-7));
  const XhmParams d;
  CHECK(d.k_pw_s_per_N * kKgfToN == Approx(kDefaultKPw).epsilon(1e-15));
  CHECK(kThesisPrintedKPw / kDefaultKPw == Approx(2.0 * kPi).epsilon(2e-3));  // the printed value: 6.29× larger
  // (5.23)'s force term Z_ac·k_pw·F_h at F_h = 0.5 kgf: 0.00244 s/m with the default, 0.01534 as printed — against
  // b/G_x = 0.1958 that is 1.2 % instead of 7.8 % of the denominator.
  CHECK(d.Z_ac * d.k_pw_s_per_N * 0.5 * kKgfToN == Approx(0.0024404).epsilon(1e-4));
  XhmParams printed = d;
  printed.k_pw_s_per_N = kThesisPrintedKPw / kKgfToN;
  CHECK(printed.Z_ac * printed.k_pw_s_per_N * 0.5 * kKgfToN == Approx(0.01534).epsilon(1e-4));
  // φ = 12.7 mm, F = 0.5 kgf: (0.0127 − 0.00227)/(0.1958 + 0.00244) = 0.05261 m/s (printed: 0.04940 m/s).
  CHECK(xhm_speed(d, 0.0127, 0.5 * kKgfToN) == Approx(0.05261).epsilon(1e-3));
  CHECK(xhm_speed(printed, 0.0127, 0.5 * kKgfToN) == Approx(0.04940).epsilon(1e-3));
}
