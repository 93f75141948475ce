#pragma once
// vf2::Controller — one VF² control tick (Fig. 3.23), allocation-free and deterministic:
//
//   FK of the virtual robot q (3.1)–(3.6) → the capsule axes of every link → nearest obstacle point
//   per capsule from the map → repulsive (3.53)/(3.45)–(3.46), self (3.64)–(3.66) and platform
//   (3.69)–(3.71) forces → attractive forces (3.27)–(3.35) → Γ = Σ H_i F (3.14), (3.23) → the virtual
//   robot Γ = I q̈ + β q̇ + κ q with joint limits (3.7) → new q.
//
// Everything is sized at construction (capsules, pairs, force records); step() never allocates, never
// throws and has loops bounded by those capacities and by the map's visit bound.
#include <array>
#include <cstdint>
#include <limits>

#include "vf2/core/dynamics.hpp"
#include "vf2/core/field/field_params.hpp"
#include "vf2/core/field/occupancy_map.hpp"
#include "vf2/core/kinematics.hpp"

namespace vf2 {

// Which nearest-point query the environment fields use.
enum class NearestMethod : std::uint8_t {
  Ours,        // exact, bounded (OccupancyMap::nearest)
  Thesis,      // the thesis's voxel index (approximate baseline)
  BruteForce,  // every point
  External,    // a caller-supplied query (used by vf2bench for the kd-tree baseline)
};
using ExternalNearestFn = field::NearestResult (*)(const void* context, const Vec3& a, const Vec3& b, double radius);

struct ControllerConfig {
  RobotModel model = thesis_vm6083_model();
  field::CapsuleSet capsules = field::thesis_capsules();
  field::PlatformSpec platform = field::thesis_platform();
  field::Vf2Params vf2{};
  NearestMethod nearest = NearestMethod::Ours;
  ExternalNearestFn external = nullptr;
  const void* external_context = nullptr;
  // Frames of the three points of the end-effector link (3.34): p_e1 = spot (13), p_e2 = nozzle bend on
  // the stream axis (12), p_e3 = off-axis point above the bend (11). See README-field.md.
  std::array<int, 3> af_frames{13, 12, 11};
  JointVec q_initial = (JointVec() << 0, 0, 0, 0, 0, 0, 0.2).finished();
  // The radius of the stream's distance check to restricted points after each step (the blast-valve
  // interlock's view, StepOutput::stream_restricted_distance): at least the stream field's d_max; the
  // control task sets it to the interlock's clearance + hysteresis.
  double restricted_watch_radius = 0.0;
  // How far along the stream direction from the nozzle exit that check looks (m): the jet does not stop at
  // the modelled spot when the spot hangs in the air (pushed back by the stream field, or aimed at a
  // recess), so the interlock judges the ray exit → exit + max(q7, reach)·n_e. 0 = the spot itself.
  double restricted_watch_reach = 0.0;
};

enum class TargetMode : std::uint8_t {
  Position,             // (3.30): one point, no orientation
  PositionOrientation,  // (3.27): point + direction n_t at the spot
  Stream,               // (3.31)–(3.33): two points, the spot and the nozzle bend (frame 12) l_s behind it
  Full,                 // (3.34)–(3.35): three points, 6-DOF
};

struct Targets {
  TargetMode mode = TargetMode::Position;
  Vec3 point = Vec3::Zero();             // ⁰p_t, the desired blasting spot
  Vec3 direction = Vec3::UnitX();        // ⁰n_t, the desired stream direction (toward the surface)
  double stream_length = 0.2;            // m, the desired q7 (Stream/Full)
  Vec3 roll_reference = Vec3::Zero();    // Full: where the nozzle's bend should point (0 = keep current)
  // The spot is held where it is while the other points turn the nozzle about it (Teleop's orientation,
  // stream-length and six-dof modes): its attraction (3.28) uses the held slope vf2.attractive.k_s_held, and so
  // does the axis point of the two-point (Stream/Full) targets (without it J7 stopped short of the set length).
  bool spot_held = false;
  // Position mode: J7 (a prismatic last joint) is held at stream_length. The spot's attraction keeps its
  // share on J1–J6 only; on J7 it is replaced by (3.28) of q7's error at k_s_held, so the generalized
  // force on J7 stays within K_att as in (3.30) and no second Cartesian pull is added ((4.36) unchanged).
  bool hold_stream_length = false;
};

struct StepInput {
  Targets targets{};
  double dt = 0.001;  // s
};

enum class ForceKind : std::uint8_t { Attractive, Repulsive, Self, Platform, Stream };  // Stream: restricted surfaces

struct ForceRecord {
  ForceKind kind = ForceKind::Attractive;
  std::int8_t capsule = -1;  // capsule index (Repulsive/Self/Platform); AF point number 0-2 (Attractive)
  std::int8_t other = -1;    // Self: the other capsule
  std::int8_t link = 0;      // frame number whose H_i carries the force
  Vec3 point = Vec3::Zero(); // where it acts (p_cl3, or the AF point)
  Vec6 wrench = Vec6::Zero();  // F = [σ; f]
  Vec3 source = Vec3::Zero();  // the obstacle point / other link point / platform point / target
  double clearance = 0.0;      // d0 (m) for field forces; distance to target for attractive ones
};

inline constexpr int kMaxForceRecords = 4 + 2 * field::kMaxCapsules + field::kMaxSelfPairs;

struct StepOutput {
  Status status = Status::Ok;
  JointVec q = JointVec::Zero();
  JointVec qd = JointVec::Zero();
  JointVec torque = JointVec::Zero();  // Γ applied this tick: Σ H_i F over forces[], plus stream_hold on J7
  // N on J7 from Targets::hold_stream_length ((3.28) of q7's error, joint space: not a Cartesian force, so
  // not in forces[]); it replaces the spot attraction's share on J7, which is then left out of Γ too.
  double stream_hold = 0.0;
  double stream_hold_replaced = 0.0;  // N, the spot attraction's share on J7 that stream_hold replaced
  Pose end_effector{};                  // ⁰T_13 after the step
  Vec3 end_effector_velocity = Vec3::Zero();
  double end_effector_speed = 0.0;
  LimitFlags limits{};
  std::array<ForceRecord, kMaxForceRecords> forces{};
  int force_count = 0;
  // Per capsule: distance from D_min to the nearest obstacle point (m), +influence when none is within
  // the influence radius; the field depth used; the nearest obstacle point.
  std::array<double, field::kMaxCapsules> clearance{};
  std::array<double, field::kMaxCapsules> er{};
  std::array<bool, field::kMaxCapsules> obstacle_found{};
  double min_self_clearance = 0.0;      // smallest d0 between configured pairs
  double min_platform_clearance = 0.0;  // smallest d0 to the platform (exact inside its field, a lower bound beyond)
  std::uint32_t points_visited = 0;     // by the nearest-point queries this tick
  std::uint32_t nodes_visited = 0;      // hierarchy nodes visited by them (ours; 0 for the other methods)
  bool map_present = false;
  // The blast stream against restricted surfaces (a second map of restricted points only). After the step,
  // at the new pose: the nozzle exit, the smallest distance of the stream ray (exit → exit + max(q7,
  // restricted_watch_reach)·n_e) to a restricted point within the watch radius (+infinity when none is that
  // close) and that point. `restricted_checked`:
  // the distance was computed at this step's pose (a restricted map was given and the step succeeded).
  bool restricted_present = false;
  bool restricted_checked = false;
  Vec3 stream_exit = Vec3::Zero();
  double stream_restricted_distance = std::numeric_limits<double>::infinity();
  Vec3 stream_restricted_point = Vec3::Zero();
};

// Length of capsule `c`'s axis at pose `q` with every prismatic joint at the end of its range that makes
// the axis shorter (both ends are tried): the length EB's D_min must cover the link at, (3.39). Init-time
// helper (runs FK twice), used by the controller and the configuration validator.
[[nodiscard]] double shortest_axis_length(const RobotModel& model, const field::CapsuleSpec& c, const JointVec& q);

class Controller {
 public:
  // Validates the configuration; throws std::invalid_argument (init time only) naming what is wrong.
  explicit Controller(const ControllerConfig& config);

  // Places the virtual robot at rest at q (clamped to the joint limits).
  [[nodiscard]] Status reset(const JointVec& q);
  // One tick. `map` may be null (no environment forces). On a refused input the state is held and
  // output().status says why.
  // `restricted` (optional): the restricted points only — the stream field and the stream's distance check.
  const StepOutput& step(const StepInput& in, const field::OccupancyMap* map, const field::OccupancyMap* restricted = nullptr);
  // The stream segment at the current pose: the nozzle exit (the spot moved back by the stream length q7
  // along the stream direction) and the spot.
  void stream_segment(Vec3& exit, Vec3& spot) const;
  // The interlock's view of the real arm (issue 20): a lower bound on the stream's distance to restricted
  // points wherever the arm is now, given `q_arm` (J1–J6 as the robot last reported them; J7, not on the
  // robot link, at the virtual robot's stream length) and `excursion` (J1–J6: how far each joint can have
  // moved since that report — the caller's bound, e.g. the span of the targets sent since; J7 ignored).
  // The arm lags the virtual robot and follows the targets that reached it, which need not lie between the
  // report and the command (delayed replies: the arm still heads for an old target while the command
  // turned back), so neither pose bounds where the real nozzle is. Bound: the reported ray's distance less
  // L, a bound on how far either ray end can have moved: with joint j moving at most Δq_j about an axis at
  // distance r_j from the end (|ṗ| ≤ Σ q̇_j r_j, and r_j grows by at most 2L on the way),
  // L ≤ Σ Δq_j r_j / (1 − 2 Σ Δq_j). +infinity when no restricted point is that close; NaN when the pose
  // or the excursion is not finite or too large for the bound (Σ Δq_j ≥ 0.25 rad): the stream is then
  // unknown and the valve stays shut. Pure, no allocation.
  [[nodiscard]] double measured_stream_restricted_distance(const JointVec& q_arm, const JointVec& excursion,
                                                           const field::OccupancyMap& restricted);

  [[nodiscard]] const StepOutput& output() const { return out_; }
  [[nodiscard]] const VirtualRobot& robot() const { return robot_; }
  VirtualRobot& robot() { return robot_; }
  [[nodiscard]] const ControllerConfig& config() const { return cfg_; }
  [[nodiscard]] const FrameSet& frames() const { return fk_; }
  // The capsule axis endpoints at the current q (world).
  void capsule_axis(int capsule, Vec3& a, Vec3& b) const;
  // Points the nearest-point queries of one tick can visit at most with `map` (Ours): the sum over the
  // environment capsules of the map's window bound for each capsule's own query_extent (+1 each for the
  // warm start; README-field.md); the whole cloud for a capsule whose extent exceeds the map's
  // max_query_extent.
  [[nodiscard]] std::size_t max_points_per_tick(const field::OccupancyMap& map) const;
  // The same bound for capsule i alone (without the +1 of the warm start): the largest point count of a
  // window of its query_extent among the windows that meet the box its axis can reach (reach_box), grown
  // by its influence radius. 0 for a capsule that does not query the map.
  [[nodiscard]] std::size_t max_points_per_query(const field::OccupancyMap& map, int capsule) const;
  // Box (world) that holds capsule i's axis at every joint position within the limits: the triangle
  // inequality along the kinematic chain, the first joint's rotation about the base z axis kept exact in
  // z (init time; README-field.md "The visit bound").
  void reach_box(int capsule, Vec3& lo, Vec3& hi) const;
  // Extent of capsule i's query (its longest axis + 2 × its largest influence radius), and the largest of
  // all capsules: the map's max_query_extent must be at least this for the bound to hold.
  [[nodiscard]] double query_extent(int capsule) const;
  [[nodiscard]] double max_query_extent() const;

 private:
  void add_record(const ForceRecord& r);
  void apply(int link, const Vec3& point, const Vec6& wrench, JointVec& torque) const;
  void apply_field(ForceRecord& r, double k_max, const JointVec& qd, JointVec& torque) const;
  // The interlock's stream ray (exit → exit + max(q7, restricted_watch_reach)·n_e) at frames `fk`.
  void watch_ray(const FrameSet& fk, double q7, Vec3& exit, Vec3& end) const;
  // Er for the force of capsule `capsule`'s obstacle point found with reach `er`: `er` itself, or in the
  // approach_speed mode (3.54) of the speed at which `point` of `link` closes in on `obstacle`, at most
  // `er`, deepened from the capsule's carried depth by at most er_rate per second, shallowed at once (README-field.md).
  [[nodiscard]] double force_depth(int capsule, int link, const Vec3& point, const Vec3& obstacle, double er,
                                   const JointVec& qd, double dt);

  ControllerConfig cfg_;
  VirtualRobot robot_;
  FrameSet fk_{};
  StepOutput out_{};
  double stream_offset_ = 0.0;  // b offset of the prismatic frame: l_s = offset + stream length
  std::array<double, field::kMaxCapsules> max_length_{};
  std::array<Vec3, field::kMaxCapsules> reach_lo_{}, reach_hi_{};  // reach_box, computed at construction
  // Last tick's nearest point per capsule: a warm start for the exact search (never changes its answer).
  std::array<std::uint32_t, field::kMaxCapsules> hint_{};
  // approach_speed mode: each capsule's force depth carried from tick to tick (< 0: no obstacle point
  // last tick — the next one starts at its own (3.54) depth).
  std::array<double, field::kMaxCapsules> carried_er_{};
  std::uint32_t stream_hint_ = field::kNoHint;
  std::uint32_t measured_stream_hint_ = field::kNoHint;
  FrameSet fk_measured_{};  // scratch of measured_stream_restricted_distance
};

}  // namespace vf2
