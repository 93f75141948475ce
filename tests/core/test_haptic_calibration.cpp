// Calibration fits: steering law (B.1) and the XHM σ fit (5.17)–(5.19) on the thesis's tables.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <vector>

#include "vf2/core/haptic/calibration.hpp"
#include "vf2/core/types.hpp"

using namespace vf2;
using namespace vf2::haptic;

TEST_CASE("haptic: fit_line recovers an exact line and refuses degenerate data", "[haptic][calibration]") {
  const std::array<double, 4> x{1, 2, 3, 4}, y{3, 5, 7, 9};
  const LineFit f = fit_line(x, y);
  REQUIRE(f.ok);
  CHECK(f.slope == Approx(2.0));
  CHECK(f.intercept == Approx(1.0));
  CHECK(f.r_squared == Approx(1.0));
  const std::array<double, 3> cx{2, 2, 2}, cy{1, 2, 3};
  CHECK_FALSE(fit_line(cx, cy).ok);
  const std::array<double, 1> one{1};
  CHECK_FALSE(fit_line(one, one).ok);
  const std::array<double, 2> bad{1, std::nan("")};
  CHECK_FALSE(fit_line(bad, x).ok);
}

TEST_CASE("haptic: steering-law fit (B.1) recovers a and b from synthetic sessions", "[haptic][calibration]") {
  std::vector<SteeringSample> s;
  for (double w : {15.88, 12.7, 9.53, 6.35})
    for (double gx : {1.0, 1.75}) s.push_back({0.4453 + 0.1958 * 159.6 / (gx * w), 159.6, w, gx});
  const SteeringFit f = fit_steering_law(s);
  REQUIRE(f.line.ok);
  CHECK(f.a() == Approx(0.4453));
  CHECK(f.b() == Approx(0.1958));
}

TEST_CASE("haptic: steering-law fit of Table B.1 (one participant)", "[haptic][calibration]") {
  // Table B.1, s = 2π·25.4 mm. The thesis's (B.2) a = 0.4453, b = 0.1958 pools four participants
  // (Fig. B.2, not tabulated); this participant alone gives a = 0.6062, b = 0.2548, R² = 0.865
  // (computed independently with the closed-form OLS formulas).
  const std::vector<std::pair<double, std::vector<double>>> table{
      {15.88, {3.6623, 3.9162, 3.5687, 3.8628, 3.7959, 4.0232, 3.8227, 3.5153, 3.288, 3.1945, 3.0074, 3.2346,
               2.8202, 2.8737, 2.8336, 2.7935, 2.9138}},
      {12.7, {4.5366, 4.1375, 3.7384, 3.3925, 3.4989, 3.8315, 3.6585, 3.6851, 3.4856, 3.898, 3.8714, 3.6718,
              3.6851, 3.7251, 3.8581}},
      {9.53, {3.6561, 3.7226, 4.281, 4.4804, 4.0815, 4.0948, 4.7729, 4.2012, 4.8659, 4.6266, 4.6798, 5.8099}},
      {6.35, {7.0838, 6.8583, 7.2297, 7.4022, 7.9859, 7.7869, 7.1236}}};
  std::vector<SteeringSample> s;
  for (const auto& [w, times] : table)
    for (double t : times) s.push_back({t, 2 * kPi * 25.4, w, 1.0});
  REQUIRE(s.size() == 51);
  const SteeringFit f = fit_steering_law(s);
  REQUIRE(f.line.ok);
  CHECK(f.a() == Approx(0.60620).epsilon(1e-4));
  CHECK(f.b() == Approx(0.25485).epsilon(1e-4));
  CHECK(f.line.r_squared == Approx(0.8652).epsilon(1e-3));
}

TEST_CASE("haptic: XHM fit of Table 5.4's nine cells", "[haptic][calibration]") {
  // Table 5.4: average σ (mm) for measured forces 0.2015/0.3829/0.5254 kgf and 15.6/51.4/87 RPM.
  const std::array<double, 3> force{0.2015, 0.3829, 0.5254};
  const std::array<double, 3> rpm{15.6, 51.4, 87.0};
  const double sigma[3][3] = {{0.5772, 0.8753, 1.0297}, {0.8012, 1.4337, 1.8062}, {1.0975, 1.6247, 2.1941}};
  std::vector<XhmSample> per_rev_s, per_rad_s;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      per_rev_s.push_back({force[i], rpm[j] / 60.0, sigma[i][j]});
      per_rad_s.push_back({force[i], rpm[j] * 2 * kPi / 60.0, sigma[i][j]});
    }
  const XhmFit rev = fit_xhm(per_rev_s);
  const XhmFit rad = fit_xhm(per_rad_s);
  REQUIRE(rev.line.ok);
  REQUIRE(rad.line.ok);
  // Independently computed OLS of the nine cells: σ = 2.1795·F·f + 0.5813 (f in rev/s),
  // i.e. 0.34687·F·ω + 0.5813 with ω in rad/s. Same intercept; slope differs by 2π.
  CHECK(rev.k() == Approx(2.17945).epsilon(1e-4));
  CHECK(rev.sigma0() == Approx(0.58127).epsilon(1e-4));
  CHECK(rad.k() == Approx(2.17945 / (2 * kPi)).epsilon(1e-4));
  CHECK(rad.sigma0() == Approx(rev.sigma0()));
  // The thesis prints (5.17) σ = 2.3·F·ω + 0.5675 "with ω in rad/s". The nine cells support the
  // slope only per rev/s and only to ≈ 5 % (2.18 vs 2.3), the intercept to ≈ 2.4 % (0.581 vs 0.5675);
  // the thesis probably fitted per-participant data. These bounds document how close it is.
  CHECK(std::abs(rev.k() - 2.3) / 2.3 < 0.06);
  CHECK(std::abs(rev.sigma0() - 0.5675) / 0.5675 < 0.03);
  CHECK(rev.line.r_squared > 0.9);
}
