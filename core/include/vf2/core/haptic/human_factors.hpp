#pragma once
// Human-factor model of chapter 5: Index of Performance, control scales, the steering law and the
// eXtended Hand Movement (XHM) model. Pure functions; SI units (m, s, N, rad) unless a name says so.
#include <cstdint>

#include "vf2/core/types.hpp"

namespace vf2::haptic {

// (5.1)/(5.2)/(C.5): φ = P(−w/2 < x < w/2) for x ~ N(0, σ²) = erf(w / (2√2 σ)), exact.
[[nodiscard]] double two_sided_probability(double path_width, double sigma);
// Same, from z = w/(2σ): P(−z < Z < z) = erf(z/√2).
[[nodiscard]] double two_sided_probability_z(double z);
// (5.3) O_acc = φ/σ, 1/m.
[[nodiscard]] double pointing_accuracy(double path_width, double sigma);
// (5.4) IP = ṗ_e·φ/σ, 1/s when speed is m/s and σ is m (the thesis tabulates with speed in mm/s
// and σ in mm, which gives the same number: the units cancel to 1/s).
[[nodiscard]] double index_of_performance(double speed, double path_width, double sigma);

// (5.12): σ of the distance r_a from the centre of a circular track around its radius r_b,
// accumulated sample by sample (fixed size, no allocation).
class CircularTrackSigma {
 public:
  explicit CircularTrackSigma(double track_radius = 0.375) : r_b_(track_radius) {}
  void reset() { sum_sq_ = 0.0; sum_speed_ = 0.0; n_ = 0; inside_ = 0; }
  // `r_a`: distance of the point from the track centre; `speed`: its speed (for IP); `width`: φ.
  void add(double r_a, double speed = 0.0, double width = 0.0);
  // Convenience: a point and the track's centre and plane normal (the distance is measured in the plane).
  void add_point(const Vec3& p, const Vec3& centre, const Vec3& normal, double speed = 0.0, double width = 0.0);
  [[nodiscard]] double sigma() const;  // sqrt(Σ(r_a − r_b)²/N)
  [[nodiscard]] double mean_speed() const { return n_ ? sum_speed_ / static_cast<double>(n_) : 0.0; }
  [[nodiscard]] double fraction_inside() const { return n_ ? static_cast<double>(inside_) / static_cast<double>(n_) : 0.0; }
  [[nodiscard]] std::uint64_t count() const { return n_; }
  [[nodiscard]] double radius() const { return r_b_; }

 private:
  double r_b_;
  double sum_sq_ = 0.0;
  double sum_speed_ = 0.0;
  std::uint64_t n_ = 0;
  std::uint64_t inside_ = 0;
};

// ---- control scales (5.5)–(5.11)
// (5.5) ∅_obj = 2 d_v tan(α_v/2) + ∅_scn
[[nodiscard]] double object_plane_size(double view_distance, double fov_rad, double screen_size);
// (5.7) G_e = ∅_scn / (2 d_v tan(α_v/2) + ∅_scn)
[[nodiscard]] double display_scale(double view_distance, double fov_rad, double screen_size);
// (5.10) G_h = 1/k_sc
[[nodiscard]] double movement_scale(double k_sc);
// (5.11) G_x = G_e/G_h = k_sc ∅_scn / (2 d_v tan(α_v/2) + ∅_scn)
[[nodiscard]] double control_scale(double view_distance, double fov_rad, double screen_size, double k_sc);

// ---- movement-time models
// (5.13) Fitts with accuracy: MT = a + b log2(s / (G_x(φ − Z_ac σ)) + 1)
[[nodiscard]] double fitts_movement_time(double a, double b, double s, double G_x, double width, double Z_ac, double sigma);
// (5.21) steering with accuracy, constant width: MT = a + b s / (G_x(φ − Z_ac σ)); (B.1) is σ = 0.
[[nodiscard]] double steering_movement_time(double a, double b, double s, double G_x, double width, double Z_ac, double sigma);
// (5.22) v_a = G_x(φ − Z_ac σ)/b
[[nodiscard]] double steering_speed(double b, double G_x, double width, double Z_ac, double sigma);

// ---- XHM
// (5.17)'s k̂ = 2.3 mm/(kgf·rev/s). The thesis writes "ω in radian/sec" and turns it into (5.20)'s
// 0.00767 m/(kgf·m/s) with v = ω·r; but Table 5.4's speeds are 15.6/51.4/87 RPM and its nine cells fit
// 2.18 per rev/s (0.347 per rad/s, tests/core/test_haptic_calibration.cpp): the 2.3 is per rev/s, so per
// linear speed (v = 2π r f, r = 0.3 m) k_pw = 2.3/(2π·0.3) = 1.220 mm/(kgf·m/s), 2π times smaller than
// printed. The default is that value; (5.20)/(5.24) as printed are reproduced with kThesisPrintedKPw.
inline constexpr double kThesisKHatMmPerKgfRevS = 2.3;  // (5.17), per rev/s (Table 5.4)
inline constexpr double kThesisRotatingRadiusM = 0.3;   // §5.3.2.1: the rotating point's radius
inline constexpr double kThesisPrintedKPw = 0.00767;    // (5.20) as printed, m/(kgf·m/s): ω taken in rad/s
inline constexpr double kDefaultKPw = kThesisKHatMmPerKgfRevS * 1e-3 / (2.0 * kPi * kThesisRotatingRadiusM);
struct XhmParams {
  double k_pw_s_per_N = kDefaultKPw / kKgfToN;  // σ = k_pw·F_h·v_a + σ0 (5.19); 0.001220 m/(kgf·m/s), see above
  double sigma0_m = 0.0005675;               // (5.20)
  double b_s = 0.1958;                       // steering-law speed coefficient b (B.2), s
  double a_s = 0.4453;                       // start/stop time a (B.2), s
  double G_x = 1.0;                          // control scale (5.11)
  double Z_ac = 4.0;                         // 4σ → 95.4 % (§5.3.3)
};
// (5.19) σ = k_pw F_h v_a + σ0, m (F_h in N, v_a in m/s).
[[nodiscard]] double xhm_sigma(const XhmParams& p, double force_N, double speed);
// (5.23) v_a = (φ − Z_ac σ0) / (b/G_x + Z_ac k_pw F_h), m/s; 0 when the width cannot hold Z_ac σ0.
[[nodiscard]] double xhm_speed(const XhmParams& p, double width, double force_N);
// (5.17) → (5.20): a σ(F, ω) fit on a circle of radius r, rewritten per linear speed: k_pw = k̂/r (ω in rad/s,
// the thesis's arithmetic).
[[nodiscard]] double k_pw_from_angular(double k_hat, double radius);
// The same for a k̂ fitted per rev/s (Table 5.4's unit): v = 2π r f, k_pw = k̂/(2π r).
[[nodiscard]] double k_pw_from_revolutions(double k_hat, double radius);

}  // namespace vf2::haptic
