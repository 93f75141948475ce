#include "vf2/core/haptic/human_factors.hpp"

#include <algorithm>
#include <cmath>

namespace vf2::haptic {

double two_sided_probability_z(double z) { return z > 0.0 ? std::erf(z / std::sqrt(2.0)) : 0.0; }

double two_sided_probability(double width, double sigma) {
  if (!(sigma > 0.0)) return width > 0.0 ? 1.0 : 0.0;  // no scatter: always inside a positive width
  return two_sided_probability_z(width / (2.0 * sigma));  // (5.2)
}

double pointing_accuracy(double width, double sigma) { return two_sided_probability(width, sigma) / sigma; }  // (5.3)

double index_of_performance(double speed, double width, double sigma) {
  return speed * pointing_accuracy(width, sigma);  // (5.4)
}

void CircularTrackSigma::add(double r_a, double speed, double width) {
  const double e = r_a - r_b_;
  sum_sq_ += e * e;
  sum_speed_ += speed;
  if (std::abs(e) < width / 2.0) ++inside_;
  ++n_;
}

void CircularTrackSigma::add_point(const Vec3& p, const Vec3& centre, const Vec3& normal, double speed, double width) {
  const Vec3 n = normal.normalized();
  Vec3 d = p - centre;
  d -= n * n.dot(d);
  add(d.norm(), speed, width);
}

double CircularTrackSigma::sigma() const {
  return n_ ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : 0.0;  // (5.12)
}

double object_plane_size(double d_v, double fov, double scn) { return 2.0 * d_v * std::tan(fov / 2.0) + scn; }  // (5.5)
double display_scale(double d_v, double fov, double scn) { return scn / object_plane_size(d_v, fov, scn); }   // (5.7)
double movement_scale(double k_sc) { return 1.0 / k_sc; }                                                     // (5.10)
double control_scale(double d_v, double fov, double scn, double k_sc) {
  return display_scale(d_v, fov, scn) / movement_scale(k_sc);  // (5.11)
}

double fitts_movement_time(double a, double b, double s, double G_x, double w, double Z, double sigma) {
  return a + b * std::log2(s / (G_x * (w - Z * sigma)) + 1.0);  // (5.13)
}
double steering_movement_time(double a, double b, double s, double G_x, double w, double Z, double sigma) {
  return a + b * s / (G_x * (w - Z * sigma));  // (5.21)
}
double steering_speed(double b, double G_x, double w, double Z, double sigma) {
  return G_x * (w - Z * sigma) / b;  // (5.22)
}

double xhm_sigma(const XhmParams& p, double F, double v) { return p.k_pw_s_per_N * F * v + p.sigma0_m; }  // (5.19)

double xhm_speed(const XhmParams& p, double w, double F) {
  const double num = w - p.Z_ac * p.sigma0_m;
  const double den = p.b_s / p.G_x + p.Z_ac * p.k_pw_s_per_N * std::abs(F);
  if (!(num > 0.0) || !(den > 0.0)) return 0.0;
  return num / den;  // (5.23)
}

double k_pw_from_angular(double k_hat, double radius) { return k_hat / radius; }
double k_pw_from_revolutions(double k_hat, double radius) { return k_hat / (2.0 * kPi * radius); }

}  // namespace vf2::haptic
