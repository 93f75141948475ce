// shortest_axis_length (controller.hpp): a capsule's axis at its shortest, for (3.39)'s EB coverage check.
// In a file of its own so that the configuration validator can use it without the whole controller
// (the fuzz build links only what config/ needs).
#include <algorithm>
#include <limits>

#include "vf2/core/controller.hpp"
#include "vf2/core/kinematics.hpp"

namespace vf2 {

using field::CapsuleSpec;

double shortest_axis_length(const RobotModel& model, const CapsuleSpec& c, const JointVec& q) {
  double shortest = std::numeric_limits<double>::infinity();
  for (int end = 0; end < 2; ++end) {
    JointVec qq = q;
    for (int j = 0; j < kJoints; ++j) {
      const JointSpec& js = model.joints[static_cast<std::size_t>(j)];
      if (js.type == JointType::Prismatic) qq[j] = end == 0 ? js.min : js.max;
    }
    FrameSet fk{};
    if (forward_kinematics(model, qq, fk) != Status::Ok) continue;
    const Vec3 a = fk[c.frame_a].apply(c.local_a);
    const Vec3 b = fk[c.frame_b].apply(c.local_b);
    shortest = std::min(shortest, (b - a).norm());
  }
  return shortest;
}

}  // namespace vf2
