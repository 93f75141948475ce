#include "vf2/core/haptic/calibration.hpp"

#include <cmath>

namespace vf2::haptic {

LineFit fit_line(std::span<const double> x, std::span<const double> y) {
  LineFit f;
  const std::size_t n = x.size() < y.size() ? x.size() : y.size();
  f.samples = n;
  if (n < 2) return f;
  // Two passes about the means: numerically stable for large offsets (e.g. MT ≈ seconds, x ≈ tens).
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) return f;
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - mx, dy = y[i] - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  if (!(sxx > 0.0)) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double ss_res = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - (f.intercept + f.slope * x[i]);
    ss_res += r * r;
  }
  f.r_squared = syy > 0.0 ? 1.0 - ss_res / syy : 1.0;
  f.rms_residual = std::sqrt(ss_res / static_cast<double>(n));
  f.ok = true;
  return f;
}

SteeringFit fit_steering_law(std::span<const SteeringSample> samples) {
  std::vector<double> x, y;
  x.reserve(samples.size());
  y.reserve(samples.size());
  for (const auto& s : samples) {
    x.push_back(s.distance / (s.G_x * s.width));  // (B.1) regressor s/(G_x φ)
    y.push_back(s.movement_time_s);
  }
  return SteeringFit{fit_line(x, y)};
}

XhmFit fit_xhm(std::span<const XhmSample> samples) {
  std::vector<double> x, y;
  x.reserve(samples.size());
  y.reserve(samples.size());
  for (const auto& s : samples) {
    x.push_back(s.force * s.rate);  // (5.18)/(5.19) regressor F_h·ω or F_h·v_a
    y.push_back(s.sigma);
  }
  return XhmFit{fit_line(x, y)};
}

}  // namespace vf2::haptic
