#pragma once
// Least-squares calibration of the human-factor models from recorded sessions (init/offline code:
// these functions may allocate; they are not for the control tick).
//
//  * steering law (B.1): MT = a + b·s/(G_x φ)      → a, b
//  * XHM σ fit (5.17)–(5.19): σ = k·F_h·x + σ0      → k, σ0, with x = ω (5.18) or v_a (5.19)
// The thesis stresses these parameters differ per operator and device; the fits are the tool.
#include <cstddef>
#include <span>
#include <vector>

namespace vf2::haptic {

struct LineFit {
  bool ok = false;           // false with fewer than 2 samples, a constant regressor or non-finite data
  double intercept = 0.0;
  double slope = 0.0;
  double r_squared = 0.0;
  double rms_residual = 0.0;
  std::size_t samples = 0;
};

// Ordinary least squares y = intercept + slope·x.
[[nodiscard]] LineFit fit_line(std::span<const double> x, std::span<const double> y);

struct SteeringSample {
  double movement_time_s = 0.0;  // MT of one traversal
  double distance = 0.0;         // s (any length unit, same as width)
  double width = 0.0;            // φ
  double G_x = 1.0;              // control scale of the session
};
struct SteeringFit {
  LineFit line{};                // intercept = a (s), slope = b (s)
  [[nodiscard]] double a() const { return line.intercept; }
  [[nodiscard]] double b() const { return line.slope; }
};
[[nodiscard]] SteeringFit fit_steering_law(std::span<const SteeringSample> samples);

struct XhmSample {
  double force = 0.0;   // F_h (kgf or N — the fit keeps the unit it is given)
  double rate = 0.0;    // ω (rad/s) for (5.18) or v_a (m/s) for (5.19)
  double sigma = 0.0;   // measured σ
};
struct XhmFit {
  LineFit line{};       // slope = k̂_pw (or k_pw), intercept = σ0
  [[nodiscard]] double k() const { return line.slope; }
  [[nodiscard]] double sigma0() const { return line.intercept; }
};
[[nodiscard]] XhmFit fit_xhm(std::span<const XhmSample> samples);

}  // namespace vf2::haptic
