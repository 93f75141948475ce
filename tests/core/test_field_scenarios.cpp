// Lockstep scenario tests reproducing the thesis's case studies (no devices, 1 kHz simulated ticks).
// Each prints its measured numbers (run with -s to see them) and asserts the thesis's qualitative finding.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <tuple>
#include <vector>

#include "vf2/core/controller.hpp"
#include "vf2/core/scene/bridge_scene.hpp"

using namespace vf2;
using vf2::field::MapConfig;
using vf2::field::OccupancyMap;

namespace {
std::unique_ptr<OccupancyMap> make_map(const scene::Scene& s, std::size_t n, std::uint64_t seed = 1) {
  MapConfig c;
  c.bounds_min = Vec3(-2.5, -2.5, -1.0);
  c.bounds_max = Vec3(2.5, 2.5, 2.5);
  c.max_points = n;
  auto m = std::make_unique<OccupancyMap>(c);
  const auto rep = m->load(s.sample(n, seed));
  REQUIRE(rep.status == Status::Ok);
  return m;
}
// Exact smallest distance from any capsule's axis to the cloud minus its radius (brute force, independent
// of the controller's own query).
double min_clearance(const Controller& c, const OccupancyMap& map) {
  double m = 1e9;
  for (int i = 0; i < c.config().capsules.count; ++i) {
    Vec3 a, b;
    c.capsule_axis(i, a, b);
    const auto r = map.nearest_brute_force(a, b, 10.0);
    if (r.found) m = std::min(m, r.distance - c.config().capsules.capsules[static_cast<std::size_t>(i)].radius);
  }
  return m;
}
double angle(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }
}  // namespace

TEST_CASE("scenario 1 (Fig. 3.24): through the hole of a plate to targets 2, 3, 4, never inside D_min") {
  scene::Scene s;
  // A 1.2 × 1.0 m plate across the workspace at x = 1.13 m with a 220 mm hole centred on (1.13, 0, 0.82): placed
  // relative to the arm's distal links (bridge_scene.hpp, BridgeLayout: 180 mm down and out since the shoulder
  // was corrected), like the targets.
  s.plate_with_hole("plate", Vec3(1.13, -0.6, 0.32), Vec3(0, 1.2, 0), Vec3(0, 0, 1.0), Vec3(1.13, 0, 0.82), 0.22);
  auto map = make_map(s, 20'000);
  ControllerConfig cfg;
  Controller c(cfg);
  std::vector<Vec3> targets{Vec3(0.98, 0.0, 0.80), Vec3(1.33, 0.0, 0.84), Vec3(1.33, 0.08, 0.90), Vec3(1.33, -0.08, 0.78)};
  double worst_clearance = 1e9;
  StepInput in;
  // Point + orientation with a free stream length: the blast stream reaches through the hole while the
  // nozzle and wrist stay clear of its rim. (With the stream length fixed short, the VM-6083's bent
  // nozzle, 267 mm tall, and its wrist do not fit through the hole inside their fields: the robot stops
  // ~9 cm in front of the plate, which is the fields doing their job; see README-field.md.)
  in.targets.mode = TargetMode::PositionOrientation;
  in.targets.direction = Vec3(1, 0, 0.15).normalized();
  for (std::size_t k = 0; k < targets.size(); ++k) {
    // Only the four targets are given; the target point glides to each in 2 s (a cursor's motion), the
    // path itself is the robot's.
    const Vec3 from = k == 0 ? c.output().end_effector.p : targets[k - 1];
    for (int t = 0; t < 5000; ++t) {
      in.targets.point = from + (targets[k] - from) * std::min(1.0, t / 2000.0);
      c.step(in, map.get());
      if (t % 10 == 0) worst_clearance = std::min(worst_clearance, min_clearance(c, *map));
    }
    const double err = (c.output().end_effector.p - targets[k]).norm();
    Vec3 tip_a, tip_b;
    c.capsule_axis(c.config().capsules.count - 1, tip_a, tip_b);  // the nozzle tip
    INFO("target " << k + 1 << " error " << err << ", nozzle tip at x = " << tip_b.x());
    CHECK(err < 0.03);
    if (k > 0) CHECK(c.output().end_effector.p.x() > 1.13);  // the spot is beyond the plate
  }
  WARN("plate with a hole: smallest clearance to D_min " << worst_clearance * 1000 << " mm");
  CHECK(worst_clearance > 0.0);
}

namespace {
// The target moves at `speed` along a 600 × 300 mm raster on the I-beam web (3 passes); returns the
// mean |‖ṗ_e‖ − speed| over the path after the first second, and the mean orientation error.
struct Tracking {
  double speed_error = 0.0;
  double angle_error = 0.0;
};
Tracking raster(double speed, const OccupancyMap* map, bool raster_path) {
  const scene::BridgeLayout layout;
  ControllerConfig cfg;
  Controller c(cfg);
  const Vec3 face = layout.raster_center - Vec3(0.002, 0, 0);  // 2 mm in front of the web
  std::vector<Vec3> way;
  if (raster_path) {
    for (int row = 0; row < 4; ++row) {
      const double z = face.z() + 0.15 - 0.1 * row;
      const double y0 = (row % 2 == 0) ? -0.3 : 0.3;
      way.push_back(Vec3(face.x(), y0, z));
      way.push_back(Vec3(face.x(), -y0, z));
    }
  } else {
    way.push_back(Vec3(face.x(), -0.25, face.z()));  // a 500 mm straight line (Fig. 3.28)
    way.push_back(Vec3(face.x(), 0.25, face.z()));
  }
  StepInput in;
  in.targets.mode = TargetMode::PositionOrientation;
  in.targets.direction = Vec3::UnitX();  // normal to the web
  in.targets.point = way[0];
  for (int t = 0; t < 4000; ++t) c.step(in, map);  // settle on the start
  double path_len = 0.0;
  for (std::size_t i = 1; i < way.size(); ++i) path_len += (way[i] - way[i - 1]).norm();
  const int ticks = static_cast<int>(path_len / speed / in.dt);
  double sum_speed = 0.0, sum_angle = 0.0;
  int n = 0;
  for (int t = 0; t < ticks; ++t) {
    double s = speed * t * in.dt;
    std::size_t seg = 0;
    while (seg + 2 < way.size() && s > (way[seg + 1] - way[seg]).norm()) {
      s -= (way[seg + 1] - way[seg]).norm();
      ++seg;
    }
    in.targets.point = way[seg] + (way[seg + 1] - way[seg]).normalized() * std::min(s, (way[seg + 1] - way[seg]).norm());
    const auto& o = c.step(in, map);
    if (t * in.dt > 1.0) {
      sum_speed += std::abs(o.end_effector_speed - speed);
      sum_angle += angle(o.end_effector.R.col(2), in.targets.direction);
      ++n;
    }
  }
  return Tracking{sum_speed / n, sum_angle / n};
}
}  // namespace

TEST_CASE("scenario 2 (Fig. 3.26–3.27): constant-speed raster on the I-beam, speed error grows with speed") {
  auto map = make_map(scene::default_bridge_scene(), scene::kThesisCloudPoints);
  const Tracking v15 = raster(0.015, map.get(), true);
  const Tracking v35 = raster(0.035, map.get(), true);
  const Tracking v75 = raster(0.075, map.get(), true);
  WARN("I-beam raster mean speed error: 15 mm/s → " << v15.speed_error * 1000 << " mm/s, 35 mm/s → "
                                                    << v35.speed_error * 1000 << " mm/s, 75 mm/s → "
                                                    << v75.speed_error * 1000 << " mm/s");
  CHECK(v15.speed_error < v35.speed_error);
  CHECK(v35.speed_error < v75.speed_error);
  CHECK(v15.speed_error < 0.5 * 0.015);  // the slow pass is tracked (error under half the speed)
}

TEST_CASE("scenario 3 (Fig. 3.28): orientation along a 500 mm line, the error grows with speed") {
  auto map = make_map(scene::default_bridge_scene(), 50'000);
  std::vector<double> err;
  for (double v : {0.015, 0.035, 0.075, 0.115}) err.push_back(raster(v, map.get(), false).angle_error);
  WARN("500 mm line mean orientation error (deg): 15 → " << err[0] / kDegToRad << ", 35 → " << err[1] / kDegToRad
                                                        << ", 75 → " << err[2] / kDegToRad << ", 115 → "
                                                        << err[3] / kDegToRad);
  CHECK(err[0] < err[1]);
  CHECK(err[1] < err[2]);
  CHECK(err[2] < err[3]);
}

namespace {
struct WallResult {
  double worst_clearance = 1e9;  // smallest clearance to D_min of any link (m)
  double late_joint_speed = 0.0;  // largest |q̇_j|, J1–J6, over the last second (rad/s)
  double late_swing = 0.0;        // largest max − min of q_j, J1–J6, over the last second (rad)
};
// The cursor (target) is pulled 0.5 m behind a wall and held there for 4 s. The wall stands 50 mm in front of
// the nozzle tip capsule at the zero pose (tip capsule up to x = 0.898 m + r 30 mm; the plane x = 0.98), and the
// target 0.5 m behind it at the height of the zero pose's blasting spot (z 0.76 m + 10 mm).
WallResult wall_run(double k_f, field::ErMode mode = field::ErParams{}.mode) {
  scene::Scene s;
  s.rectangle("wall", Vec3(0.98, -1.0, 0.12), Vec3(0, 2.0, 0), Vec3(0, 0, 1.5));  // the plane x = 0.98
  auto map = make_map(s, 20'000);
  ControllerConfig cfg;
  cfg.vf2.k_f = k_f;
  cfg.vf2.er.mode = mode;
  Controller c(cfg);
  StepInput in;
  in.targets.mode = TargetMode::Position;
  in.targets.point = Vec3(1.48, 0.0, 0.77);
  WallResult r;
  JointVec lo = JointVec::Constant(1e9), hi = JointVec::Constant(-1e9);
  for (int t = 0; t < 4000; ++t) {
    const auto& o = c.step(in, map.get());
    if (t >= 3000) {
      r.late_joint_speed = std::max(r.late_joint_speed, o.qd.head<6>().cwiseAbs().maxCoeff());
      lo = lo.cwiseMin(o.q);
      hi = hi.cwiseMax(o.q);
      r.late_swing = (hi - lo).head<6>().maxCoeff();
    }
    if (t % 5 == 0) r.worst_clearance = std::min(r.worst_clearance, min_clearance(c, *map));
  }
  return r;
}
}  // namespace

TEST_CASE("scenario 4 (Fig. 4.15): wall and (4.36): K_f satisfying it holds, violating it penetrates") {
  const field::Vf2Params p{};
  // (4.36) with the separation the cursor is pulled to and the smallest field depth (the floor).
  const double separation = 0.5;
  const double kf_min = field::min_repulsive_gain(p.attractive.k_att1, p.attractive.k_s, separation, p.er.er_min);
  const double held = wall_run(kf_min).worst_clearance;
  const double broke = wall_run(0.2 * p.attractive.k_att1).worst_clearance;  // far below (4.36), and below K_att itself
  WARN("wall: (4.36) K_f = " << kf_min << " N → smallest clearance " << held * 1000 << " mm; K_f = "
                             << 0.2 * p.attractive.k_att1 << " N → " << broke * 1000 << " mm");
  CHECK(held > 0.0);
  CHECK(broke < 0.0);
}

TEST_CASE("scenario 4b: with (4.36)'s stiff K_f the arm comes to rest at the wall with approach_speed Er, not with (3.54)") {
  // (3.54) scales Er with ‖ṗ_e‖ whichever way the arm moves: thrown back by the stiff field it keeps a deep
  // field while it recedes, is pushed on, and is pulled in again: a limit cycle at the joint speed limits.
  // approach_speed deepens a link's field only while that link closes in, so the field dissipates.
  const field::Vf2Params p{};
  const double kf_min = field::min_repulsive_gain(p.attractive.k_att1, p.attractive.k_s, 0.5, p.er.er_min);
  const WallResult thesis = wall_run(kf_min, field::ErMode::EndEffectorSpeed);
  const WallResult ours = wall_run(kf_min, field::ErMode::ApproachSpeed);
  const WallResult thesis_default = wall_run(p.k_f, field::ErMode::EndEffectorSpeed);
  const WallResult ours_default = wall_run(p.k_f, field::ErMode::ApproachSpeed);
  for (const auto& [name, kf, th, us] : {std::tuple{"(4.36)", kf_min, thesis, ours}, std::tuple{"default", p.k_f, thesis_default, ours_default}})
    WARN("wall, " << name << " K_f = " << kf << " N, last second, (3.54) / approach_speed: joint swing "
                  << th.late_swing / kDegToRad << " / " << us.late_swing / kDegToRad << " deg, largest joint speed "
                  << th.late_joint_speed / kDegToRad << " / " << us.late_joint_speed / kDegToRad
                  << " deg/s; clearance " << th.worst_clearance * 1000 << " / " << us.worst_clearance * 1000 << " mm");
  // Settled: what remains with approach_speed is a chatter of a few deg/s from the sampled surface (also there
  // with a fixed Er) and a slow drift along the wall; (3.54) keeps the arm swinging at 100+ deg/s.
  for (const WallResult* r : {&ours, &ours_default}) {
    CHECK(r->worst_clearance > 0.0);
    CHECK(r->late_joint_speed < 20.0 * kDegToRad);
  }
  // The negative control: with (3.54) the arm is still swinging through the field.
  CHECK(thesis.late_joint_speed > 60.0 * kDegToRad);
  CHECK(thesis_default.late_joint_speed > 60.0 * kDegToRad);
}

TEST_CASE("scenario 5 (Fig. 3.19–3.20): narrow passage between two surfaces, oscillation stays bounded") {
  scene::Scene s;
  // Two parallel plates 360 mm apart on either side of the nozzle's path.
  s.rectangle("left", Vec3(0.45, 0.18, 0.6), Vec3(0.9, 0, 0), Vec3(0, 0, 0.8));
  s.rectangle("right", Vec3(0.45, -0.18, 0.6), Vec3(0.9, 0, 0), Vec3(0, 0, 0.8));
  auto map = make_map(s, 30'000);
  ControllerConfig cfg;
  Controller c(cfg);
  StepInput in;
  in.targets.mode = TargetMode::PositionOrientation;
  in.targets.direction = Vec3::UnitX();
  in.targets.point = Vec3(1.15, 0.0, 1.0);
  JointVec lo = JointVec::Constant(1e9), hi = JointVec::Constant(-1e9);
  double worst = 1e9;
  double max_qd = 0.0;
  std::array<double, 6> peak{};
  for (int t = 0; t < 6000; ++t) {
    // A slow sideways sweep of the target inside the slot drives links toward both walls in turn.
    in.targets.point.y() = 0.06 * std::sin(2.0 * kPi * 0.25 * t * 1e-3);
    const auto& o = c.step(in, map.get());
    if (t % 10 == 0) worst = std::min(worst, min_clearance(c, *map));
    if (t > 4000) {
      lo = lo.cwiseMin(o.q);
      hi = hi.cwiseMax(o.q);
      max_qd = std::max(max_qd, o.qd.head<6>().cwiseAbs().maxCoeff());
      for (int j = 0; j < 6; ++j) peak[static_cast<std::size_t>(j)] = std::max(peak[static_cast<std::size_t>(j)], std::abs(o.qd[j]));
    }
  }
  const double swing = (hi - lo).head<6>().maxCoeff();
  for (int j = 0; j < 6; ++j) INFO("J" << j + 1 << " swing " << (hi - lo)[j] / kDegToRad << " deg, peak speed " << peak[static_cast<std::size_t>(j)] / kDegToRad);
  WARN("narrow passage: joint swing over the last 2 s " << swing / kDegToRad << " deg, peak joint speed "
                                                        << max_qd / kDegToRad << " deg/s, clearance " << worst * 1000
                                                        << " mm");
  CHECK(worst > 0.0);
  CHECK(swing < 20.0 * kDegToRad);  // bounded: of the order of the target's own sweep
  CHECK(max_qd < 60.0 * kDegToRad);
}

TEST_CASE("scenario 6: through a wrist-singular pose (q5 = 0) the joints move continuously") {
  ControllerConfig cfg;
  cfg.q_initial << 0.0, 0.0, 0.0, 0.0, 0.35, 0.0, 0.2;
  Controller c(cfg);
  StepInput in;
  in.targets.mode = TargetMode::PositionOrientation;
  const Vec3 p0 = c.output().end_effector.p;
  const Vec3 n0 = c.output().end_effector.R.col(2);
  // Rotate the desired stream direction about the J5 axis by −0.7 rad: the wrist must pass through its
  // straight (singular, J4 ∥ J6) configuration q5 = 0 to follow.
  const Vec3 axis = c.frames()[9].R.col(0);
  JointVec prev = c.robot().state().q;
  double max_jump = 0.0, min_q5 = 1e9, max_q5 = -1e9;
  for (int t = 0; t < 8000; ++t) {
    const double a = -0.7 * std::min(1.0, t / 6000.0);
    in.targets.direction = Eigen::AngleAxisd(a, axis) * n0;
    in.targets.point = p0;
    const auto& o = c.step(in, nullptr);
    max_jump = std::max(max_jump, (o.q - prev).head<6>().cwiseAbs().maxCoeff());
    min_q5 = std::min(min_q5, o.q[4]);
    max_q5 = std::max(max_q5, o.q[4]);
    prev = o.q;
  }
  WARN("wrist: q5 from " << max_q5 / kDegToRad << "° to " << min_q5 / kDegToRad << "°, largest joint step "
                         << max_jump / kDegToRad << "° per tick");
  CHECK(min_q5 < 0.0);   // q5 passed through the singular 0
  CHECK(max_q5 > 0.0);
  CHECK(max_jump < 0.5 * kDegToRad);  // no jump, let alone a 2π flip of J4/J6
  CHECK(std::abs(c.robot().state().q[3]) < kPi / 2);
  CHECK(std::abs(c.robot().state().q[5]) < kPi / 2);
}
