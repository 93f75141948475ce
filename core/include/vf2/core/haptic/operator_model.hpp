#pragma once
// A simulated operator for hardware-in-the-loop runs: it holds the device grip and follows a task
// path on a wall (circular track, I-beam raster, point-to-point), the way chapter 5 describes a person:
//
//  * speed: the steering law (5.22) with σ = 0, v_pref = speed_factor·G_x·φ/b (task m/s), slowed by the
//    force that resists the hand along its motion: v = v_pref·F_push/(F_push + F_opp)
//    (F_opp = the felt force component against the motion, N; F_push = the force at which the
//    operator halves its speed). Without HFSC the operator does NOT slow itself to the XHM speed
//    (5.23) — that is what HFSC adds, by making the resistance felt.
//  * scatter: the accuracy the operator actually achieves at the speed it moves. Solving the
//    steering law with its accuracy term (5.22) for the scatter at speed v, with σ of (5.19):
//        Z_ac·σ_op = b·v/G_x + Z_ac·(k_pw·F_h·v + σ0)   →   σ_op = b·v/(G_x·Z_ac) + k_pw·F_h·v + σ0.
//    At v = v_a of (5.23) this is exactly φ/Z_ac (the wanted accuracy); faster is worse. It is the
//    hand's offset from the path: an Ornstein–Uhlenbeck process (correlation time τ_c) in metres driven
//    across the path (and along the wall normal) with intensity σ_op, through a first-order lag τ_s
//    (a hand's bandwidth: the bare OU has white-noise velocity, i.e. metres per second of jitter at
//    1 kHz). At a steady speed its deviation is σ_op, with the slow wander of a corrective hand; when
//    σ_op changes (stop at a corner, start again) or the path turns, the offset follows continuously.
//    All in task units, as (5.23) is.
//  * the grip goes where the operator aims: the operator knows the workspace mapping (it sees the
//    cursor), so the aim on the wall is brought to the device by the inverse of (4.25)–(4.26). Hand
//    compliance to the spring force is not modelled (the force acts through the speed law above).
//  * no teleporting hand: on its first step the operator sees the cursor where it holds the grip
//    (origin + k_sc·R·grip, the grip from hold_grip(), the device centre by default) and, if the path
//    starts elsewhere, first moves the cursor there in a straight line (`approaching`) — a transit,
//    not a steering task: at max_speed_m_per_s, slowed by the felt force as above — then follows the
//    path.
// Seeded (own splitmix64/xoshiro256** PRNG, Box–Muller normal): same seed + same inputs → same grip path.
// Fixed size, no allocation after configure().
#include <array>
#include <cstdint>

#include "vf2/core/haptic/human_factors.hpp"
#include "vf2/core/haptic/random.hpp"
#include "vf2/core/types.hpp"

namespace vf2::haptic {

enum class TaskPathKind : std::uint8_t { CircularTrack, IBeamRaster, PointToPoint };

inline constexpr std::size_t kMaxPathVertices = 64;

struct TaskPathParams {
  TaskPathKind kind = TaskPathKind::CircularTrack;
  Vec3 centre_m{1.2, 0.0, 0.6};   // circle centre; raster/p2p: the origin corner of the plane
  Vec3 axis_u{0.0, 1.0, 0.0};     // in-plane axes of the wall (orthonormalised at configure)
  Vec3 axis_v{0.0, 0.0, 1.0};
  double radius_m = 0.375;        // §5.4.2
  double width_m = 0.04;          // φ: 20–80 mm in §5.4.2
  bool clockwise = true;          // §5.4.2: clockwise as seen looking along −(u × v)
  // I-beam raster (Fig. 3.27): passes along u of raster_width, stepping raster_pitch along v up to raster_height.
  double raster_width_m = 0.6;
  double raster_height_m = 0.3;
  double raster_pitch_m = 0.05;
  // Point-to-point: waypoints in the (u, v) plane coordinates, m, and the dwell at each.
  std::array<Vec3, kMaxPathVertices> waypoints_uv{};  // z ignored
  std::size_t waypoint_count = 0;
  double dwell_s = 0.5;
};

struct OperatorModelParams {
  std::uint64_t seed = 1;
  TaskPathParams path{};
  XhmParams xhm{};                      // k_pw, σ0, a, b, G_x (task), Z_ac
  // × the steering-law speed G_x·φ/b. 2: the operator drives about twice as fast as the speed that
  // keeps the Z_ac accuracy (the situation HFSC is for; §5.4).
  double speed_factor = 2.0;
  double push_force_N = 3.0;            // F_push: resistance that halves the speed
  double max_speed_m_per_s = 1.0;       // task-space cap
  double scatter_correlation_s = 0.4;     // τ_c
  double scatter_smoothing_s = 0.05;      // τ_s: lag of the offset (≈ 3 Hz hand bandwidth); 0 = bare OU
  double start_delay_s = 0.5;             // hold still first (the robot settles, filters fill)
};

struct OperatorInput {
  Vec3 felt_force_device = Vec3::Zero();  // the force the device renders on the grip, N
  Mat3 R_world_from_device = Mat3::Identity();  // 0_R_c
  Vec3 origin_world = Vec3::Zero();       // 0_p_h
  double k_sc = 25.0;
};

struct OperatorOutput {
  Vec3 grip_device = Vec3::Zero();   // desired grip position, device frame, m
  Vec3 intent_world = Vec3::Zero();  // where the operator aims on the wall
  Vec3 path_point_world = Vec3::Zero();
  double speed = 0.0;                // task-space speed along the path, m/s
  double sigma_m = 0.0;              // σ_op of this tick (task, m)
  double opposing_force_N = 0.0;
  bool approaching = false;          // moving the cursor from where it was to the start of the path
  bool finished = false;             // raster / point-to-point: the path is done
};

class OperatorModel {
 public:
  OperatorModel() = default;
  explicit OperatorModel(const OperatorModelParams& p) { configure(p); }
  // Builds the path (fixed arrays), seeds the generator. Returns InvalidArgument for an unusable path
  // (zero axes, zero radius, no waypoints, too many raster passes for kMaxPathVertices).
  Status configure(const OperatorModelParams& p);
  void reset();

  [[nodiscard]] OperatorOutput step(const OperatorInput& in, double dt);
  // Where the hand holds the grip now (device frame, m), before the first step(): the start of the
  // approach to the path. Default: the device centre (where homing leaves the grip).
  void hold_grip(const Vec3& grip_device);

  // Path geometry in the task (world) frame.
  [[nodiscard]] Vec3 path_point(double arc_length) const;
  [[nodiscard]] Vec3 path_tangent(double arc_length) const;
  [[nodiscard]] double path_length() const { return length_; }
  [[nodiscard]] Vec3 plane_normal() const { return normal_; }
  [[nodiscard]] double preferred_speed() const;
  // σ_op at speed v with felt force F (N): b·v/(G_x·Z_ac) + k_pw·F·v + σ0, task m.
  [[nodiscard]] double scatter_sigma(double speed, double force_N) const;
  [[nodiscard]] const OperatorModelParams& params() const { return p_; }

 private:
  [[nodiscard]] std::size_t segment_at(double s, double& local) const;
  OperatorModelParams p_{};
  Vec3 u_ = Vec3::UnitY(), v_ = Vec3::UnitZ(), normal_ = Vec3::UnitX();
  std::array<Vec3, kMaxPathVertices> vertices_{};  // world, polyline paths
  std::array<double, kMaxPathVertices> cumulative_{};  // arc length at each vertex
  std::size_t vertex_count_ = 0;
  double length_ = 0.0;
  Rng rng_{};
  double time_ = 0.0;
  double s_ = 0.0;            // arc length travelled
  double dwell_left_ = 0.0;
  std::size_t next_vertex_ = 1;
  double scatter_ = 0.0;      // initial offset across the path, in units of the first σ_op
  double scatter_normal_ = 0.0;
  Vec3 scatter_drive_ = Vec3::Zero();   // OU state w, world m
  Vec3 scatter_offset_ = Vec3::Zero();  // the hand's offset from the path (w through the lag), world m
  bool scatter_seeded_ = false;
  Vec3 grip_ = Vec3::Zero();
  bool started_ = false;
  Vec3 approach_from_ = Vec3::Zero(), approach_dir_ = Vec3::UnitX();
  double approach_length_ = 0.0, approach_s_ = 0.0;
};

}  // namespace vf2::haptic
