#include "vf2/core/haptic/hfsc.hpp"

#include <algorithm>
#include <cmath>

namespace vf2::haptic {

HfscResult hfsc_force(const HfscParams& p, double spring_force_N, const Vec3& ee_velocity_world, double k_sc,
                      const Mat3& R) {
  HfscResult r;
  r.speed = ee_velocity_world.norm();
  r.allowed_speed = xhm_speed(p.xhm, p.path_width_m, spring_force_N);  // (5.23)
  if (!p.enabled || !(r.speed > r.allowed_speed) || !(k_sc > 0.0)) return r;

  const double g_h = 1.0 / k_sc;  // (5.10)
  const double magnitude = std::min(p.k_hf_N_per_mps * g_h * (r.speed - r.allowed_speed), p.max_force_N);
  const Vec3 motion = R.transpose() * ee_velocity_world;
  const double n = motion.norm();
  if (!(n > 0.0)) return r;
  r.active = true;
  r.force_device = -magnitude * (motion / n);
  return r;
}

}  // namespace vf2::haptic
