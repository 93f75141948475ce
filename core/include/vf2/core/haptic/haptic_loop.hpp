#pragma once
// One haptic tick composed from the pieces of this folder (DESIGN.md §3):
//   device sample → guard (force_limits) → workspace mapping (4.22–4.29) → attractive targets/forces
//   and spring force (4.5–4.21) → HFSC (§5.4) → device frame → soft limit + rate limit → device.
// The robot side (FK of the virtual robot, 3D-VF², FC) is not here: it consumes `targets`/`f_att` and
// returns the end-effector points for the next tick. Fixed size, no allocation, deterministic.
#include <array>
#include <cstdint>

#include "vf2/core/haptic/force_generation.hpp"
#include "vf2/core/haptic/force_limits.hpp"
#include "vf2/core/haptic/hfsc.hpp"
#include "vf2/core/haptic/workspace.hpp"
#include "vf2/core/types.hpp"

namespace vf2::haptic {

struct HapticLoopParams {
  DeviceKind device = DeviceKind::ThreeDof;
  ThreeDofParams three_dof{};
  SixDofParams six_dof{};
  WorkspaceParams workspace{};
  HfscParams hfsc{};
  ForceLimitParams limits{};
};

struct DeviceSample {
  Vec3 position = Vec3::Zero();            // h_p_a, device frame, m
  Mat3 orientation = Mat3::Identity();     // h_R_a (6-DOF devices only)
  bool grip_button = false;                // 3-DOF: held = orientation control (4.8–4.10)
};

struct RobotFeedback {
  Vec3 p_e1 = Vec3::Zero();   // blast spot
  Vec3 p_e2 = Vec3::Zero();   // second point, on the stream axis: frame 12, the nozzle bend (thesis p_11)
  Vec3 p_e3 = Vec3::Zero();   // third point, off the axis: frame 11 (thesis p_10; 6-DOF three-point control)
  Mat3 R_e = Mat3::Identity();
  Vec3 v_e1 = Vec3::Zero();   // 0ṗ_e of the blast spot, m/s
};

struct HapticLoopOutput {
  Status status = Status::Ok;            // NonFiniteInput when the sample or the robot state was refused
  ForceFault fault = ForceFault::None;   // for the supervisor
  WorkspaceState mapping{};
  std::uint8_t target_count = 1;         // 1 (position), 2 (3-DOF orientation) or 3 (6-DOF)
  // Spelled out: `{}` would leave Eigen's vectors uninitialised (found as a telemetry hash that differed
  // between two runs in one process).
  std::array<Vec3, 3> targets{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  // targets of p_e1..3, world
  std::array<Vec3, 3> f_att{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};    // attractive forces on p_e1..3, world N
  bool orientation_mode = false;
  Vec3 spring_force_device = Vec3::Zero();  // F_h before HFSC and limits, device frame
  HfscResult hfsc{};
  DeviceWrench wrench{};                 // what goes to the device (force limited; moment reported)
  bool soft_limited = false;
  bool rate_limited = false;
};

class HapticLoop {
 public:
  HapticLoop() = default;
  explicit HapticLoop(const HapticLoopParams& p) { configure(p); }
  void configure(const HapticLoopParams& p);
  void reset();
  // Re-seat the cursor on a world point (start-up: on the end-effector, so the spring starts relaxed;
  // outside Teleop the controller does it every tick). The device guard is re-seated with it: the grip
  // may move while the loop is not stepped, and its first sample afterwards is no position jump.
  void place_cursor(const Vec3& world) {
    mapper_.place_cursor(world);
    limiter_.reseat();
  }

  // l_s of (4.17), the 6-DOF path's nozzle exit to spot distance (m): the stream length the runtime
  // holds or the operator sets. A non-finite or non-positive value is ignored (the last one is kept).
  void set_stream_length(double l_s) {
    if (l_s > 0.0 && l_s < 1e3) p_.six_dof.stream_length_m = l_s;
  }

  [[nodiscard]] HapticLoopOutput step(const DeviceSample& sample, const RobotFeedback& robot, double dt);

  [[nodiscard]] const HapticLoopParams& params() const { return p_; }
  [[nodiscard]] const WorkspaceMapper& mapper() const { return mapper_; }

 private:
  HapticLoopParams p_{};
  WorkspaceMapper mapper_{};
  ThreeDofForceGenerator three_{};
  ForceLimiter limiter_{};
  HapticLoopOutput last_{};
};

}  // namespace vf2::haptic
