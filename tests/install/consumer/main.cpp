// Prints the blasting spot of the thesis model at the zero pose (q7 = 100 mm), in mm.
#include <cstdio>

#include "vf2/config/config.hpp"
#include "vf2/core/kinematics.hpp"

int main() {
  const auto loaded = vf2::config::load_config("", "<none>");
  vf2::FrameSet fk;
  vf2::JointVec q = vf2::JointVec::Zero();
  q[6] = 0.1;
  if (!loaded.ok() || vf2::forward_kinematics(loaded.config.robot, q, fk) != vf2::Status::Ok) return 1;
  std::printf("%.1f %.1f %.1f\n", fk[13].p.x() * 1e3, fk[13].p.y() * 1e3, fk[13].p.z() * 1e3);
  return 0;
}
