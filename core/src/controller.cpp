// The composed VF² tick. No allocation, no exceptions after construction.
#include "vf2/core/controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "vf2/core/field/forces.hpp"
#include "vf2/core/field/geometry.hpp"

namespace vf2 {
namespace {
using field::CapsuleSpec;

std::string capsule_name(const CapsuleSpec& c) { return std::string(c.name.data()); }

Vec3 unit_or(const Vec3& v, const Vec3& fallback) {
  const double n = v.norm();
  return n > 1e-12 ? Vec3(v / n) : fallback;
}
// A non-negative number with two decimals, for init-time messages ("101.85").
std::string two_decimals(double v) {
  const long long c = std::llround(v * 100.0);
  const long long frac = c % 100;
  return std::to_string(c / 100) + (frac < 10 ? ".0" : ".") + std::to_string(frac);
}
std::string mm(double m) { return two_decimals(m * 1e3); }
// Box (world) holding the point `local` of frame k at every joint position within the limits. In frame 1
// coordinates the point is v = t_2 + R_2 (t_3 + … + R_k local), so ‖v‖ ≤ ρ = Σ_{j=2..k} max‖t_j‖ + ‖local‖
// (each translation (3.3) has length √(a² + b²), b over its prismatic travel). Frame 1 = T_1·v: with the
// first joint turning about the base z axis (slot Theta), the z row of Rz(θ)Rx(α) is (0, sin α, cos α)
// whatever θ, so z ∈ b_1 ± ρ and the horizontal distance is ≤ |a_1| + ρ; otherwise ‖p‖ ≤ max‖t_1‖ + ρ.
void point_reach_box(const RobotModel& m, int k, const Vec3& local, Vec3& lo, Vec3& hi) {
  auto t_max = [&m](int frame) {  // largest ‖t‖ of frame `frame` (1-based) over its joint's range
    const FrameSpec& f = m.frames[static_cast<std::size_t>(frame - 1)];
    double b = std::abs(f.b);
    if (f.slot == JointSlot::B && f.joint >= 0) {
      const JointSpec& js = m.joints[static_cast<std::size_t>(f.joint)];
      b += std::max(std::abs(js.min), std::abs(js.max));
    }
    return std::hypot(f.a, b);
  };
  Vec3 c = Vec3::Zero(), e = Vec3::Zero();  // centre and half-extents in base (frame 0) coordinates
  if (k <= 0) {
    c = local;
  } else {
    double rho = local.norm();
    for (int j = 2; j <= k; ++j) rho += t_max(j);
    const FrameSpec& f1 = m.frames[0];
    const double r1 = t_max(1) + rho;
    e = Vec3(r1, r1, r1);
    if (f1.slot == JointSlot::Theta) {
      const double horizontal = std::min(r1, std::abs(f1.a) + rho);
      c.z() = f1.b;
      e = Vec3(horizontal, horizontal, std::min(r1, rho));
    }
  }
  const Vec3 wc = m.base.apply(c);
  const Vec3 we = m.base.R.cwiseAbs() * e;  // the world box of a rotated box
  lo = wc - we;
  hi = wc + we;
}

}  // namespace

Controller::Controller(const ControllerConfig& config) : cfg_(config) {
  int offender = 0;
  if (check_model(cfg_.model, &offender) != Status::Ok)
    throw std::invalid_argument("controller: robot model invalid at " +
                                (offender >= 100 ? "joint " + std::to_string(offender - 99)
                                                 : "frame " + std::to_string(offender)));
  const int nf = cfg_.model.frame_count;
  const auto& cs = cfg_.capsules;
  if (cs.count < 0 || cs.count > field::kMaxCapsules)
    throw std::invalid_argument("controller: " + std::to_string(cs.count) + " capsules, at most " +
                                std::to_string(field::kMaxCapsules));
  for (int i = 0; i < cs.count; ++i) {
    const CapsuleSpec& c = cs.capsules[static_cast<std::size_t>(i)];
    const std::string who = "controller: capsule " + std::to_string(i) + " (" + capsule_name(c) + ")";
    if (c.frame_a < 0 || c.frame_a > nf || c.frame_b < 0 || c.frame_b > nf || c.link < 0 || c.link > nf)
      throw std::invalid_argument(who + ": frame or link outside 0.." + std::to_string(nf));
    if (!(c.radius >= 0.0) || !c.local_a.allFinite() || !c.local_b.allFinite())
      throw std::invalid_argument(who + ": radius must be ≥ 0 and offsets finite");
    if (c.shape == field::FieldShape::Ellipsoid) {
      if (!(c.k_p == 0.0 || c.k_p > 1.0))
        throw std::invalid_argument(who + ": ellipsoid K_p must be > 1 (3.39), or 0 = derived from the radius");
      const double len = shortest_axis_length(cfg_.model, c, cfg_.q_initial);
      if (!(len > 1e-6))
        throw std::invalid_argument(who + ": an ellipsoid needs an axis longer than 1 µm (its foci, (3.39))");
      // D_min must cover the link: ‖R1‖ + ‖R2‖ reaches L + 2 r_c on the capsule (field::ellipsoid_shape).
      if (c.k_p > 0.0 && c.k_p * len < len + 2.0 * c.radius - 1e-12)
        throw std::invalid_argument(who + ": ellipsoid D_min does not cover the link: K_p·L = " + mm(c.k_p * len) +
                                    " mm < L + 2·r_c = " + mm(len + 2.0 * c.radius) + " mm at its shortest axis L = " +
                                    mm(len) + " mm (3.39); K_p ≥ " +
                                    two_decimals(std::ceil(field::ellipsoid_cover_k_p(len, c.radius) * 100.0) / 100.0) +
                                    " needed, or 0 = derived");
    }
  }
  if (cs.pair_count < 0 || cs.pair_count > field::kMaxSelfPairs)
    throw std::invalid_argument("controller: too many self-collision pairs");
  for (int p = 0; p < cs.pair_count; ++p) {
    const auto& pr = cs.pairs[static_cast<std::size_t>(p)];
    if (pr.a >= cs.count || pr.b >= cs.count || pr.a == pr.b)
      throw std::invalid_argument("controller: self-collision pair " + std::to_string(p) + " names capsules " +
                                  std::to_string(pr.a) + "/" + std::to_string(pr.b) + " of " +
                                  std::to_string(cs.count));
  }
  const auto& er = cfg_.vf2.er;
  if (!(er.er_min > 0.0) || !(er.er_max >= er.er_min) || !(er.ve_max > 0.0) || !(er.er_fixed > 0.0))
    throw std::invalid_argument("controller: Er needs 0 < er_min ≤ er_max, er_fixed > 0 and ve_max > 0");
  if (!(cfg_.vf2.self_er > 0.0) || !(cfg_.vf2.platform_er > 0.0))
    throw std::invalid_argument("controller: self_er and platform_er must be > 0");
  if (!(cfg_.vf2.attractive.epsilon0 > 0.0))
    throw std::invalid_argument("controller: epsilon0 must be > 0");
  const field::StreamFieldParams& sf = cfg_.vf2.stream;
  if (!(sf.d_min >= 0.0) || !(sf.d_max > sf.d_min) || !std::isfinite(sf.d_max) || !(sf.k_f >= 0.0) || !std::isfinite(sf.k_f))
    throw std::invalid_argument("controller: the stream field needs 0 ≤ d_min < d_max (finite) and K_f ≥ 0: d_min " +
                                mm(std::fabs(sf.d_min)) + " mm, d_max " + mm(std::fabs(sf.d_max)) + " mm");
  if (!(cfg_.restricted_watch_radius >= 0.0) || !std::isfinite(cfg_.restricted_watch_radius) ||
      !(cfg_.restricted_watch_reach >= 0.0) || !std::isfinite(cfg_.restricted_watch_reach))
    throw std::invalid_argument("controller: restricted_watch_radius and restricted_watch_reach must be finite and ≥ 0");
  for (int f : cfg_.af_frames)
    if (f < 1 || f > nf) throw std::invalid_argument("controller: af_frames entry " + std::to_string(f) + " outside 1.." + std::to_string(nf));
  if (cfg_.nearest == NearestMethod::External && cfg_.external == nullptr)
    throw std::invalid_argument("controller: nearest = External needs a query function");
  const int ee = cfg_.model.end_effector_frame;
  const FrameSpec& ee_spec = cfg_.model.frames[static_cast<std::size_t>(ee - 1)];
  stream_offset_ = ee_spec.slot == JointSlot::B ? ee_spec.b : 0.0;

  robot_.configure(cfg_.model);
  if (robot_.reset(cfg_.q_initial) != Status::Ok) throw std::invalid_argument("controller: q_initial not finite");
  (void)forward_kinematics(cfg_.model, robot_.state().q, fk_);
  // Longest axis of each capsule: its length now plus the travel of any prismatic joint between its frames.
  for (int i = 0; i < cs.count; ++i) {
    Vec3 a, b;
    capsule_axis(i, a, b);
    const CapsuleSpec& c = cs.capsules[static_cast<std::size_t>(i)];
    double len = (b - a).norm();
    for (int j = 0; j < kJoints; ++j) {
      const int k = cfg_.model.joint_frame[static_cast<std::size_t>(j)];
      const auto& js = cfg_.model.joints[static_cast<std::size_t>(j)];
      if (js.type == JointType::Prismatic && k > std::min(c.frame_a, c.frame_b) && k <= std::max(c.frame_a, c.frame_b))
        len += js.max - js.min;
    }
    max_length_[static_cast<std::size_t>(i)] = len;
    Vec3 la, ha, lb, hb;
    point_reach_box(cfg_.model, c.frame_a, c.local_a, la, ha);
    point_reach_box(cfg_.model, c.frame_b, c.local_b, lb, hb);
    reach_lo_[static_cast<std::size_t>(i)] = la.cwiseMin(lb);  // every axis point is between a and b
    reach_hi_[static_cast<std::size_t>(i)] = ha.cwiseMax(hb);
  }
  out_.q = robot_.state().q;
  out_.end_effector = fk_[ee];
  hint_.fill(field::kNoHint);
  carried_er_.fill(-1.0);
}

Status Controller::reset(const JointVec& q) {
  const Status s = robot_.reset(q);
  if (s != Status::Ok) return s;
  (void)forward_kinematics(cfg_.model, robot_.state().q, fk_);
  out_ = StepOutput{};
  hint_.fill(field::kNoHint);
  carried_er_.fill(-1.0);
  out_.q = robot_.state().q;
  out_.end_effector = fk_[cfg_.model.end_effector_frame];
  return Status::Ok;
}

void Controller::capsule_axis(int i, Vec3& a, Vec3& b) const {
  const CapsuleSpec& c = cfg_.capsules.capsules[static_cast<std::size_t>(i)];
  a = fk_[c.frame_a].apply(c.local_a);  // (3.37)
  b = fk_[c.frame_b].apply(c.local_b);  // (3.38)
}

double Controller::query_extent(int i) const {
  const double er_max = cfg_.vf2.er.mode == field::ErMode::Fixed ? cfg_.vf2.er.er_fixed : cfg_.vf2.er.er_max;
  const CapsuleSpec& c = cfg_.capsules.capsules[static_cast<std::size_t>(i)];
  const double L = max_length_[static_cast<std::size_t>(i)];
  double reach = c.radius + er_max;
  if (c.shape == field::FieldShape::Ellipsoid) {
    // With a configured K_p, D_max's major diameter K_p·L + 2·Er grows with L; with a derived one it is
    // L + 2(r_c + Er). Either way the longest axis gives the widest ellipsoid.
    const field::EllipsoidShape sh = field::ellipsoid_shape(L, c.k_p, c.radius, er_max);
    reach = std::max(field::ellipsoid_reach(L, sh.k_p, sh.er), 0.5 * (sh.d_max - L));
  }
  return L + 2.0 * reach;
}

double Controller::max_query_extent() const {
  double e = 0.0;
  for (int i = 0; i < cfg_.capsules.count; ++i) e = std::max(e, query_extent(i));
  return e;
}

void Controller::reach_box(int i, Vec3& lo, Vec3& hi) const {
  lo = reach_lo_[static_cast<std::size_t>(i)];
  hi = reach_hi_[static_cast<std::size_t>(i)];
}

std::size_t Controller::max_points_per_query(const field::OccupancyMap& map, int i) const {
  const auto ii = static_cast<std::size_t>(i);
  if (!cfg_.capsules.capsules[ii].environment) return 0;
  // The query's box (the axis' box grown by the influence reach) lies in the reach box grown by the same
  // reach, half of (query_extent − L) — the windows elsewhere cannot hold a query of this capsule.
  const double E = query_extent(i);
  const double reach = 0.5 * (E - max_length_[ii]);
  const Vec3 g = Vec3::Constant(reach);
  return map.max_points_in_window(E, reach_lo_[ii] - g, reach_hi_[ii] + g);
}

std::size_t Controller::max_points_per_tick(const field::OccupancyMap& map) const {
  // Per environment capsule: the map's window bound for that capsule's own extent (axis length + 2 ×
  // its largest influence radius) among the windows its reach box meets, +1 for the warm-start hint. A
  // capsule whose extent exceeds the map's configured one gets the whole cloud (max_points_in_window says so).
  std::size_t n = 0;
  for (int i = 0; i < cfg_.capsules.count; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    if (cfg_.capsules.capsules[ii].environment) n += max_points_per_query(map, i) + 1;
  }
  return n;
}

void Controller::add_record(const ForceRecord& r) {
  if (out_.force_count < kMaxForceRecords) out_.forces[static_cast<std::size_t>(out_.force_count++)] = r;
}

void Controller::apply(int link, const Vec3& point, const Vec6& wrench, JointVec& torque) const {
  torque += joint_torque(cfg_.model, fk_, link, point, wrench);  // Γ += H_i(q, p_f) F, (3.14)
}

void Controller::apply_field(ForceRecord& r, double k_max, const JointVec& qd, JointVec& torque) const {
  // Field damping (ours, not in the thesis): inside a field, the approach speed of the point along the
  // force direction is damped with b · |f|/K_f, which fades with the sigmoid to 0 at D_max. Without it the
  // stiff explicit fields chatter at the joint speed limits in narrow passages (scenario 5).
  const Jacobian j = point_jacobian(cfg_.model, fk_, r.link, r.point);
  const double mag = r.wrench.tail<3>().norm();
  if (cfg_.vf2.field_damping > 0.0 && mag > 0.0 && k_max > 0.0) {
    const Vec3 dir = r.wrench.tail<3>() / mag;
    const double approach = (j.bottomRows<3>() * qd).dot(dir);  // < 0 when moving into the obstacle
    if (approach < 0.0) r.wrench.tail<3>() -= cfg_.vf2.field_damping * (mag / k_max) * approach * dir;
  }
  torque += j.transpose() * r.wrench;  // Γ += H_i(q, p_f) F, (3.14)
}

double Controller::force_depth(int capsule, int link, const Vec3& point, const Vec3& obstacle, double er,
                               const JointVec& qd, double dt) {
  if (cfg_.vf2.er.mode != field::ErMode::ApproachSpeed) return er;
  // (3.54) with the approach speed of the link's closest point in place of ‖ṗ_e‖. With ‖ṗ_e‖ the field is
  // as deep while the link recedes as while it closes in, so a stiff field throws the arm back and keeps
  // pushing: the arm oscillates in the field at its speed limits (fig-4-15-kf). Deep only while closing in,
  // the field does more work against an approach than for the retreat that follows: it dissipates.
  const Jacobian j = point_jacobian(cfg_.model, fk_, link, point);
  const Vec3 away = unit_or(point - obstacle, Vec3::UnitZ());
  const double approach = -(j.bottomRows<3>() * qd).dot(away);  // > 0 while closing in
  const double target = std::min(er, field::er_from_speed(std::max(0.0, approach), cfg_.vf2.er));
  // The depth is carried and moves toward (3.54) at most er_rate·dt per tick. Recomputed afresh every tick,
  // F = (3.53)(d0, Er(v)) is a force of the speed with a gain ∂F/∂v = ∂F/∂Er · k_Er/Ve_max (≈ 150 N·s/m per
  // capsule at d0 = 100 mm, Er = 200 mm, K_f = 30 N) that the explicit integration of the virtual robot
  // cannot carry: one tick's force reversed the approach, the next tick's depth fell to Er_min, the
  // attraction pulled back — a one-tick kick every ≈ 19 ticks (fault campaign seed 60). er_rate = 0 keeps
  // that per-tick depth (the negative control of the continuity test).
  double& carried = carried_er_[static_cast<std::size_t>(capsule)];
  const double rate = cfg_.vf2.er.er_rate;
  if (!(rate > 0.0) || carried < 0.0) {
    carried = target;  // first tick with an obstacle point: d0 ≈ the reach there, so (3.53) ≈ 0 either way
  } else {
    carried = std::min(target, carried + rate * dt);  // deepens at most er_rate·dt per tick, shallows at once
  }
  return std::min(er, carried);
}

namespace {
// The stream segment of frames `fk` with stream length q7: the nozzle exit and the spot (n_e of (3.26)).
void stream_of(const FrameSet& fk, int ee, double q7, Vec3& exit, Vec3& spot) {
  spot = fk[ee].p;
  const Vec3 dir = unit_or(fk[ee].p - fk[ee - 1].p, fk[ee].R.col(2));
  exit = spot - q7 * dir;
}
}  // namespace

void Controller::stream_segment(Vec3& exit, Vec3& spot) const {
  stream_of(fk_, cfg_.model.end_effector_frame, robot_.state().q[kJoints - 1], exit, spot);
}

void Controller::watch_ray(const FrameSet& fk, double q7, Vec3& exit, Vec3& end) const {
  stream_of(fk, cfg_.model.end_effector_frame, q7, exit, end);
  // The jet reaches on beyond a short stream: judged to restricted_watch_reach from the exit.
  if (cfg_.restricted_watch_reach > q7 && q7 > 1e-9) end = exit + (cfg_.restricted_watch_reach / q7) * (end - exit);
}

namespace {
// How far point p can move per unit motion of joint j (revolute: its distance to the axis' origin,
// which bounds the perpendicular lever; prismatic: 1). The axis conventions of point_jacobian.
double joint_lever(const RobotModel& m, const FrameSet& fk, int j, const Vec3& p) {
  const int k = m.joint_frame[static_cast<std::size_t>(j)];
  if (k < 1) return 0.0;
  switch (m.frames[static_cast<std::size_t>(k - 1)].slot) {
    case JointSlot::Theta: return (p - fk[k - 1].p).norm();
    case JointSlot::Alpha: return (p - fk[k].p).norm();
    case JointSlot::B: return 1.0;
    case JointSlot::None: break;
  }
  return 0.0;
}
}  // namespace

double Controller::measured_stream_restricted_distance(const JointVec& q_arm, const JointVec& excursion,
                                                       const field::OccupancyMap& restricted) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const double q7 = robot_.state().q[kJoints - 1];
  JointVec q = q_arm;
  q[kJoints - 1] = q7;
  if (!q.allFinite() || !excursion.allFinite() || forward_kinematics(cfg_.model, q, fk_measured_) != Status::Ok)
    return kNaN;
  Vec3 exit_meas, end_meas;
  watch_ray(fk_measured_, q7, exit_meas, end_meas);
  double turn = 0.0, reach_exit = 0.0, reach_end = 0.0;  // Σ Δq_j (revolute), Σ Δq_j r_j for each ray end
  for (int j = 0; j < kJoints - 1; ++j) {
    const double dq = std::fabs(excursion[j]);
    const int k = cfg_.model.joint_frame[static_cast<std::size_t>(j)];
    if (k >= 1 && cfg_.model.frames[static_cast<std::size_t>(k - 1)].slot != JointSlot::B) turn += dq;
    reach_exit += dq * joint_lever(cfg_.model, fk_measured_, j, exit_meas);
    reach_end += dq * joint_lever(cfg_.model, fk_measured_, j, end_meas);
  }
  if (!(turn < 0.25)) return kNaN;  // beyond what the first-order bound can vouch for
  const double lag = std::max(reach_exit, reach_end) / (1.0 - 2.0 * turn);
  const double watch = std::max(cfg_.vf2.stream.d_max, cfg_.restricted_watch_radius) + lag;
  const field::NearestResult nr = restricted.nearest(exit_meas, end_meas, watch, measured_stream_hint_);
  measured_stream_hint_ = nr.found ? nr.index : field::kNoHint;
  return nr.found ? nr.distance - lag : kNone;
}

const StepOutput& Controller::step(const StepInput& in, const field::OccupancyMap* map, const field::OccupancyMap* restricted) {
  out_.restricted_present = restricted != nullptr;
  out_.restricted_checked = false;
  const Targets& t = in.targets;
  if (!t.point.allFinite() || !t.direction.allFinite() || !std::isfinite(t.stream_length) ||
      !t.roll_reference.allFinite() || !std::isfinite(in.dt)) {
    out_.status = Status::NonFiniteInput;
    return out_;
  }
  if (!(in.dt > 0.0)) {
    out_.status = Status::InvalidArgument;
    return out_;
  }
  const field::Vf2Params& k = cfg_.vf2;
  const RobotModel& model = cfg_.model;
  const int ee = model.end_effector_frame;
  const JointState s0 = robot_.state();
  out_.force_count = 0;
  out_.points_visited = 0;
  out_.nodes_visited = 0;
  out_.map_present = map != nullptr;

  // 1. FK of the virtual robot (3.4) and the end-effector speed ṗ_e = J q̇.
  if (forward_kinematics(model, s0.q, fk_) != Status::Ok) {
    out_.status = Status::NonFiniteState;
    return out_;
  }
  const Jacobian j_ee = point_jacobian(model, fk_, ee, fk_[ee].p);
  const Vec3 v_ee = j_ee.bottomRows<3>() * s0.qd;

  // 2. Field depth Er: (3.54) or (3.57)–(3.59), floored at er_min.
  //    approach_speed (ours): the query reaches Er_max; each force's Er is (3.54) of its own approach speed.
  JointVec er_joint = JointVec::Constant(k.er.er_min);
  double er_scalar = k.er.er_fixed;
  if (k.er.mode == field::ErMode::EndEffectorSpeed) er_scalar = field::er_from_speed(v_ee.norm(), k.er);
  if (k.er.mode == field::ErMode::ApproachSpeed) er_scalar = k.er.er_max;
  if (k.er.mode == field::ErMode::JointVelocity) er_joint = field::er_from_joint_velocity(j_ee, s0.qd, k.er);

  JointVec torque = JointVec::Zero();
  const auto& cs = cfg_.capsules;
  std::array<Vec3, field::kMaxCapsules> axis_a{}, axis_b{};
  for (int i = 0; i < cs.count; ++i) capsule_axis(i, axis_a[static_cast<std::size_t>(i)], axis_b[static_cast<std::size_t>(i)]);

  // 3. Environment: nearest obstacle point per capsule and its repulsive force.
  for (int i = 0; i < cs.count; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    const CapsuleSpec& c = cs.capsules[ii];
    double er = er_scalar;
    if (k.er.mode == field::ErMode::JointVelocity) {
      er = k.er.er_min;  // the largest Er of the joints that move this link
      for (int j = 0; j < kJoints; ++j)
        if (joint_moves_link(model, j, c.link)) er = std::max(er, er_joint[j]);
    }
    out_.er[ii] = er;
    out_.clearance[ii] = er;
    out_.obstacle_found[ii] = false;
    if (!c.environment || map == nullptr) {
      carried_er_[ii] = -1.0;
      continue;
    }
    const Vec3& a = axis_a[ii];
    const Vec3& b = axis_b[ii];
    if (c.shape == field::FieldShape::SweptSphere) {
      const double influence = c.radius + er;  // D_max = r_c + Er
      field::NearestResult nr;
      switch (cfg_.nearest) {
        case NearestMethod::Ours: nr = map->nearest(a, b, influence, hint_[ii]); break;
        case NearestMethod::Thesis: nr = map->nearest_thesis(a, b, influence); break;
        case NearestMethod::BruteForce: nr = map->nearest_brute_force(a, b, influence); break;
        case NearestMethod::External: nr = cfg_.external(cfg_.external_context, a, b, influence); break;
      }
      out_.points_visited += nr.visited;
      out_.nodes_visited += nr.nodes;
      hint_[ii] = nr.found ? nr.index : field::kNoHint;
      if (!nr.found) {
        carried_er_[ii] = -1.0;
        continue;
      }
      const field::PointSegment ps = field::closest_point_segment(nr.point, a, b);  // p_cl3 (3.47)–(3.49)
      const double d0 = ps.distance - c.radius;                                     // (3.51)
      out_.clearance[ii] = d0;
      out_.obstacle_found[ii] = true;
      const double er_force = force_depth(i, c.link, ps.point, nr.point, er, s0.qd, in.dt);
      const Vec3 f = field::repulsive_force(ps.point, nr.point, d0, er_force, k.k_f, Vec3::UnitZ());  // (3.53)
      if (f.squaredNorm() == 0.0) continue;
      ForceRecord r;
      r.kind = ForceKind::Repulsive;
      r.capsule = static_cast<std::int8_t>(i);
      r.link = static_cast<std::int8_t>(c.link);
      r.point = ps.point;
      r.wrench.tail<3>() = f;  // (3.52): no moment
      r.source = nr.point;
      r.clearance = d0;
      apply_field(r, k.k_f, s0.qd, torque);
      add_record(r);
    } else {
      // K_p and Er as the ratios (3.39)/(3.40)/(3.45) need, from r_c and the depth in metres.
      const double len = std::max((b - a).norm(), 1e-6);  // > 1 µm at init (constructor); no division by 0
      const field::EllipsoidShape sh = field::ellipsoid_shape(len, c.k_p, c.radius, er);
      field::NearestResult nr = cfg_.nearest == NearestMethod::BruteForce
                                    ? map->nearest_ellipsoid_brute_force(a, b, sh.d_max)
                                    : map->nearest_ellipsoid(a, b, sh.d_max, hint_[ii]);  // min Cx (3.42)
      out_.points_visited += nr.visited;
      out_.nodes_visited += nr.nodes;
      hint_[ii] = nr.found ? nr.index : field::kNoHint;
      if (!nr.found) {
        carried_er_[ii] = -1.0;
        continue;
      }
      field::EllipsoidField ef = field::ellipsoid_field(nr.point, a, b, sh.k_p, sh.er, k.k_f);
      if (k.er.mode == field::ErMode::ApproachSpeed) {
        const double er_force = force_depth(i, c.link, ef.p_cl3, nr.point, er, s0.qd, in.dt);
        const field::EllipsoidShape shf = field::ellipsoid_shape(len, c.k_p, c.radius, er_force);
        ef = field::ellipsoid_field(nr.point, a, b, shf.k_p, shf.er, k.k_f);
      }
      const double d0 = 0.5 * (nr.distance - ef.d_min);  // gap to D_min along the major axis
      out_.clearance[ii] = d0;
      out_.obstacle_found[ii] = true;
      if (ef.magnitude == 0.0) continue;
      ForceRecord r;
      r.kind = ForceKind::Repulsive;
      r.capsule = static_cast<std::int8_t>(i);
      r.link = static_cast<std::int8_t>(c.link);
      r.point = ef.p_cl3;
      r.wrench.tail<3>() = ef.magnitude * unit_or(ef.p_cl3 - nr.point, Vec3::UnitZ());  // (3.46)
      r.source = nr.point;
      r.clearance = d0;
      apply_field(r, k.k_f, s0.qd, torque);
      add_record(r);
    }
  }

  // 4. Self-collision between the configured pairs, on the distal link (3.60)–(3.66).
  // A pair is skipped only when a conservative lower bound on its clearance, |m_h − m_l| − half_h − half_l −
  // r_h − r_l (midpoints m, half-lengths: no point of a segment is farther than its half-length from its
  // midpoint), is beyond both self_er (no force) and the smallest clearance already computed exactly (it
  // cannot be the minimum). So the forces, their order and min_self_clearance are those of the full loop,
  // bit for bit; the pair with the smallest bound is computed first so that the minimum is small early.
  out_.min_self_clearance = std::numeric_limits<double>::infinity();
  {
    constexpr double kSelfSkipMargin = 1e-9;  // m: far above the rounding of either distance
    std::array<Vec3, field::kMaxCapsules> mid{};
    std::array<double, field::kMaxCapsules> half{};
    for (int i = 0; i < cs.count; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      mid[ii] = 0.5 * (axis_a[ii] + axis_b[ii]);
      half[ii] = 0.5 * (axis_b[ii] - axis_a[ii]).norm();
    }
    // reach[p]: the centre distance² at and beyond which the pair's clearance is ≥ the threshold t is
    // (half_h + half_l + r_h + r_l + t)²; computed below with t = max(self_er, minimum so far).
    std::array<double, field::kMaxSelfPairs> centre_sq{}, extent{};
    int first = -1;
    double first_lb = std::numeric_limits<double>::infinity();
    for (int p = 0; p < cs.pair_count; ++p) {
      const auto& pr = cs.pairs[static_cast<std::size_t>(p)];
      const auto ih = static_cast<std::size_t>(std::max(pr.a, pr.b)), il = static_cast<std::size_t>(std::min(pr.a, pr.b));
      const auto pp = static_cast<std::size_t>(p);
      centre_sq[pp] = (mid[ih] - mid[il]).squaredNorm();
      extent[pp] = half[ih] + half[il] + cs.capsules[ih].radius + cs.capsules[il].radius + kSelfSkipMargin;
      const double lb = std::sqrt(centre_sq[pp]) - extent[pp];
      if (lb < first_lb) {
        first_lb = lb;
        first = p;
      }
    }
    field::SegmentSegment first_ss{};
    if (first >= 0) {
      const auto& pr = cs.pairs[static_cast<std::size_t>(first)];
      const auto ih = static_cast<std::size_t>(std::max(pr.a, pr.b)), il = static_cast<std::size_t>(std::min(pr.a, pr.b));
      first_ss = field::closest_segment_segment(axis_a[ih], axis_b[ih], axis_a[il], axis_b[il]);
      out_.min_self_clearance =  // (3.63); std::min as the loop below takes it
          std::min(out_.min_self_clearance, first_ss.distance - cs.capsules[ih].radius - cs.capsules[il].radius);
    }
    for (int p = 0; p < cs.pair_count; ++p) {
      const auto& pr = cs.pairs[static_cast<std::size_t>(p)];
      const int hi = std::max(pr.a, pr.b), lo = std::min(pr.a, pr.b);
      const auto ih = static_cast<std::size_t>(hi), il = static_cast<std::size_t>(lo);
      const auto pp = static_cast<std::size_t>(p);
      if (p != first) {
        const double reach = extent[pp] + std::max(k.self_er, out_.min_self_clearance);
        if (reach > 0.0 && centre_sq[pp] >= reach * reach) continue;  // clearance ≥ self_er and ≥ the minimum
      }
      const field::SegmentSegment ss =
          p == first ? first_ss : field::closest_segment_segment(axis_a[ih], axis_b[ih], axis_a[il], axis_b[il]);
      const double d0 = ss.distance - cs.capsules[ih].radius - cs.capsules[il].radius;  // (3.63)
      out_.min_self_clearance = std::min(out_.min_self_clearance, d0);
      if (d0 >= k.self_er) continue;
      const Vec3 dir = unit_or(ss.point1 - ss.point2, Vec3::UnitZ());
      ForceRecord r;
      r.kind = ForceKind::Self;
      r.capsule = static_cast<std::int8_t>(hi);
      r.other = static_cast<std::int8_t>(lo);
      r.link = static_cast<std::int8_t>(cs.capsules[ih].link);
      r.point = ss.point1;
      r.wrench.tail<3>() = field::repulsive_magnitude(d0, k.self_er, k.k_f_self) * dir;  // (3.66)
      r.source = ss.point2;
      r.clearance = d0;
      apply_field(r, k.k_f_self, s0.qd, torque);
      add_record(r);
    }
  }

  // 5. Platform (3.67)–(3.71).
  out_.min_platform_clearance = std::numeric_limits<double>::infinity();
  if (cfg_.platform.enabled) {
    for (int i = 0; i < cs.count; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const CapsuleSpec& c = cs.capsules[ii];
      if (!c.platform) continue;
      // Cheap lower bound first (midpoint to box minus half the axis): the exact segment–box distance is
      // computed only for capsules that may be inside the platform's field. Beyond it the reported
      // clearance is this lower bound.
      const Vec3 mid = 0.5 * (axis_a[ii] + axis_b[ii]);
      const double lb = field::closest_point_box(mid, cfg_.platform.box).distance -
                        0.5 * (axis_b[ii] - axis_a[ii]).norm() - c.radius - cfg_.platform.radius;
      if (lb >= k.platform_er) {
        out_.min_platform_clearance = std::min(out_.min_platform_clearance, lb);
        continue;
      }
      const field::SegmentBox sb = field::closest_segment_box(axis_a[ii], axis_b[ii], cfg_.platform.box);
      const double d0 = sb.distance - c.radius - cfg_.platform.radius;  // (3.69)
      out_.min_platform_clearance = std::min(out_.min_platform_clearance, d0);
      if (d0 >= k.platform_er) continue;
      ForceRecord r;
      r.kind = ForceKind::Platform;
      r.capsule = static_cast<std::int8_t>(i);
      r.link = static_cast<std::int8_t>(c.link);
      r.point = sb.segment_point;
      r.wrench.tail<3>() = field::repulsive_magnitude(d0, k.platform_er, k.k_f_platform) *
                           unit_or(sb.segment_point - sb.box_point, cfg_.platform.box.axes.col(2));  // (3.71)
      r.source = sb.box_point;
      r.clearance = d0;
      apply_field(r, k.k_f_platform, s0.qd, torque);
      add_record(r);
    }
  }

  // 5b. The blast stream against restricted surfaces: (3.53) on the segment nozzle exit → spot.
  const field::StreamFieldParams& sf = k.stream;
  if (restricted != nullptr && sf.enabled) {
    Vec3 exit, spot;
    stream_segment(exit, spot);
    const field::NearestResult nr = restricted->nearest(exit, spot, sf.d_max, stream_hint_);
    out_.points_visited += nr.visited;
    out_.nodes_visited += nr.nodes;
    if (nr.found) {
      const field::PointSegment ps = field::closest_point_segment(nr.point, exit, spot);
      const double d0 = ps.distance - sf.d_min;
      const Vec3 f = field::repulsive_force(ps.point, nr.point, d0, sf.d_max - sf.d_min, sf.k_f,
                                            unit_or(exit - spot, Vec3::UnitZ()));  // on the axis: back along the stream
      if (f.squaredNorm() > 0.0) {
        ForceRecord r;
        r.kind = ForceKind::Stream;
        r.link = static_cast<std::int8_t>(ee);
        r.point = ps.point;
        r.wrench.tail<3>() = f;
        r.source = nr.point;
        r.clearance = d0;
        apply_field(r, sf.k_f, s0.qd, torque);
        add_record(r);
      }
    }
  }

  // 6. Attractive forces (3.27)–(3.35), each at its own point through its own H_i.
  {
    const auto& af = cfg_.af_frames;
    const Vec3 n_e = end_effector_direction(model, fk_);  // (3.26)
    const Vec3 n_t = unit_or(t.direction, n_e);
    const Vec3 p_e1 = fk_[af[0]].p;
    std::array<Vec3, 3> pe{p_e1, fk_[af[1]].p, fk_[af[2]].p};
    std::array<Vec3, 3> pt{t.point, Vec3::Zero(), Vec3::Zero()};
    int n_points = 1;
    bool orientation = t.mode == TargetMode::PositionOrientation;
    if (t.mode == TargetMode::Stream || t.mode == TargetMode::Full) {
      const double l_s = stream_offset_ + t.stream_length;  // frame 12 (bend) to spot: 97 mm to the exit + stream
      pt[1] = field::stream_target(t.point, n_t, l_s);      // (3.33)
      n_points = 2;
    }
    if (t.mode == TargetMode::Full) {
      pt[2] = field::roll_target(pt[1], n_t, pe[1], pe[2], unit_or(pe[0] - pe[1], n_e), t.roll_reference);  // (3.35)
      n_points = 3;
    }
    field::AttractiveParams held = k.attractive;
    held.k_s = k.attractive.k_s_held;
    field::AttractiveParams axis_points = k.attractive;
    axis_points.k_att1 *= k.attractive.axis_point_weight;
    const int j7 = kJoints - 1;
    const bool hold_j7 = t.mode == TargetMode::Position && t.hold_stream_length &&
                         model.joints[static_cast<std::size_t>(j7)].type == JointType::Prismatic;
    const double tau7_before = torque[j7];
    out_.stream_hold = 0.0;
    out_.stream_hold_replaced = 0.0;
    for (int n = 0; n < n_points; ++n) {
      const auto nn = static_cast<std::size_t>(n);
      // Held: the spot (and, for Stream targets, the axis point that turns the nozzle or sets J7 about it)
      // at the held slope; Full targets' axis points keep k_s, weighted (the lag of six-dof: boards/README.md).
      const field::AttractiveParams& ka = n == 0                     ? (t.spot_held ? held : k.attractive)
                                          : t.mode == TargetMode::Full ? axis_points
                                          : t.spot_held                ? held
                                                                       : k.attractive;
      ForceRecord r;
      r.kind = ForceKind::Attractive;
      r.capsule = static_cast<std::int8_t>(n);
      r.link = static_cast<std::int8_t>(af[nn]);
      r.point = pe[nn];
      r.wrench = field::attractive_wrench(pe[nn], pt[nn], n_e, n_t, orientation && n == 0, ka);
      r.source = pt[nn];
      r.clearance = (pt[nn] - pe[nn]).norm();
      apply(r.link, r.point, r.wrench, torque);
      add_record(r);
    }
    if (hold_j7) {
      // J7 held at the operator's stream length: (3.28) on q7's error in place of the spot's share.
      const double e7 = t.stream_length - s0.q[j7];
      const double f7 = e7 == 0.0 ? 0.0 : field::attractive_magnitude(std::fabs(e7), held.k_att1, held.k_s, held.epsilon0);
      out_.stream_hold = std::copysign(f7, e7);
      out_.stream_hold_replaced = torque[j7] - tau7_before;
      torque[j7] = tau7_before + out_.stream_hold;
    }
  }

  // 7. The virtual robot (3.7), (3.23) with limits.
  out_.torque = torque;
  const Status ds = robot_.step(torque, in.dt);
  out_.status = ds;
  out_.limits = robot_.last_limits();
  out_.q = robot_.state().q;
  out_.qd = robot_.state().qd;
  if (forward_kinematics(model, out_.q, fk_) == Status::Ok) {
    out_.end_effector = fk_[ee];
    out_.end_effector_velocity = point_jacobian(model, fk_, ee, fk_[ee].p).bottomRows<3>() * out_.qd;
    out_.end_effector_speed = out_.end_effector_velocity.norm();
    // 8. The stream's distance to restricted points at the new pose (what the valve interlock judges).
    if (restricted != nullptr && ds == Status::Ok) {
      Vec3 exit, end;
      watch_ray(fk_, robot_.state().q[kJoints - 1], exit, end);
      const double watch = std::max(sf.d_max, cfg_.restricted_watch_radius);
      const field::NearestResult nr = restricted->nearest(exit, end, watch, stream_hint_);
      stream_hint_ = nr.found ? nr.index : field::kNoHint;
      out_.points_visited += nr.visited;
      out_.nodes_visited += nr.nodes;
      out_.stream_exit = exit;
      out_.stream_restricted_distance = nr.found ? nr.distance : std::numeric_limits<double>::infinity();
      out_.stream_restricted_point = nr.point;
      out_.restricted_checked = true;
    }
  }
  return out_;
}

}  // namespace vf2
