// Restricted surfaces (issue 20): the blast stream's field (3.53) on the segment nozzle exit → spot from
// restricted points only, the stream's distance check after each step (the interlock's input, exact:
// equal to a brute-force distance over the points), and the blast-valve interlock's hysteresis gate.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "vf2/core/blast_interlock.hpp"
#include "vf2/core/controller.hpp"
#include "vf2/core/field/forces.hpp"
#include "vf2/core/field/geometry.hpp"
#include "vf2/core/field/material.hpp"
#include "vf2/core/kinematics.hpp"

using namespace vf2;
using field::MapConfig;
using field::OccupancyMap;

namespace {
double brute(const std::vector<MapPoint>& pts, const Vec3& a, const Vec3& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const MapPoint& p : pts) best = std::min(best, field::closest_point_segment(p.cast<double>(), a, b).distance);
  return best;
}
}  // namespace

TEST_CASE("material classes: names, bytes and the merge priority") {
  using field::MaterialClass;
  CHECK(std::string(field::to_string(MaterialClass::Restricted)) == "restricted");
  CHECK(field::material_class_from_name("blast") == MaterialClass::Blast);
  CHECK_FALSE(field::material_class_from_name("plywood").has_value());
  CHECK(field::material_class_from_byte(2) == MaterialClass::Structure);
  CHECK_FALSE(field::material_class_from_byte(4).has_value());
  CHECK(field::material_priority(MaterialClass::Restricted) > field::material_priority(MaterialClass::Blast));
  CHECK(field::material_priority(MaterialClass::Blast) > field::material_priority(MaterialClass::Structure));
  CHECK(field::material_priority(MaterialClass::Structure) > field::material_priority(MaterialClass::Unknown));
}

TEST_CASE("stream field: (3.53) on the stream segment from a restricted point, the distance check exact") {
  ControllerConfig cfg;
  cfg.vf2.field_damping = 0.0;  // the pure law
  cfg.restricted_watch_radius = 0.07;
  Controller c(cfg);
  Vec3 exit, spot;
  c.stream_segment(exit, spot);
  CHECK((spot - exit).norm() == Approx(cfg.q_initial[kJoints - 1]).margin(1e-9));  // exit → spot is q7
  const Vec3 dir = (spot - exit).normalized();
  Vec3 side = dir.cross(Vec3::UnitZ());
  if (side.norm() < 0.3) side = dir.cross(Vec3::UnitY());
  side.normalize();
  // One restricted point 100 mm to the side of the stream's middle: inside the field (d_min 60, d_max 160).
  const Vec3 mid = 0.5 * (exit + spot);
  const std::vector<MapPoint> pts{(mid + 0.10 * side).cast<float>()};
  MapConfig mc;
  mc.max_points = 4;
  OccupancyMap restricted(mc);
  REQUIRE(restricted.load(pts).status == Status::Ok);
  StepInput in;
  in.targets.point = spot;  // no attraction to speak of: the stream field alone
  const StepOutput& o = c.step(in, nullptr, &restricted);
  REQUIRE(o.status == Status::Ok);
  int stream_forces = 0;
  for (int i = 0; i < o.force_count; ++i) {
    const ForceRecord& r = o.forces[static_cast<std::size_t>(i)];
    if (r.kind != ForceKind::Stream) continue;
    ++stream_forces;
    // The closest point of the segment, d0 = 100 − 60 mm, Er = 100 mm: (3.53)'s magnitude, pushing away.
    const double d0 = 0.10 - cfg.vf2.stream.d_min;
    CHECK(r.clearance == Approx(d0).margin(1e-6));
    CHECK(r.wrench.tail<3>().norm() == Approx(field::repulsive_magnitude(d0, 0.10, cfg.vf2.stream.k_f)).epsilon(1e-6));
    CHECK(r.wrench.tail<3>().normalized().dot(-side) > 0.999);
    CHECK(r.link == cfg.model.end_effector_frame);
  }
  CHECK(stream_forces == 1);
  // After the step: the distance of the new stream to the point, = brute force; found within the watch radius.
  CHECK(o.restricted_present);
  CHECK(o.restricted_checked);
  Vec3 e2, s2;
  c.stream_segment(e2, s2);
  CHECK(o.stream_restricted_distance == Approx(brute(pts, e2, s2)).epsilon(1e-12));
  CHECK(o.stream_restricted_distance > 0.099);
}

TEST_CASE("stream field: off, or no restricted map: no stream force, nothing checked") {
  ControllerConfig cfg;
  cfg.vf2.stream.enabled = false;
  Controller c(cfg);
  Vec3 exit, spot;
  c.stream_segment(exit, spot);
  const std::vector<MapPoint> pts{(spot + Vec3(0.0, 0.0, 0.03)).cast<float>()};
  MapConfig mc;
  mc.max_points = 4;
  OccupancyMap restricted(mc);
  REQUIRE(restricted.load(pts).status == Status::Ok);
  StepInput in;
  in.targets.point = spot;
  const StepOutput& o = c.step(in, nullptr, &restricted);
  for (int i = 0; i < o.force_count; ++i) CHECK(o.forces[static_cast<std::size_t>(i)].kind != ForceKind::Stream);
  // The check still runs (the interlock needs it even with the field off).
  CHECK(o.restricted_checked);
  CHECK(o.stream_restricted_distance < 0.05);
  Controller c2{ControllerConfig{}};
  const StepOutput& o2 = c2.step(in, nullptr);
  CHECK_FALSE(o2.restricted_present);
  CHECK_FALSE(o2.restricted_checked);
}

TEST_CASE("stream check: the jet's reach beyond a spot held in the air") {
  ControllerConfig cfg;
  cfg.vf2.stream.enabled = false;
  cfg.restricted_watch_reach = 0.5;  // judged 500 mm from the exit; the stream is 250 mm
  cfg.restricted_watch_radius = 0.1;
  Controller c(cfg);
  Vec3 exit, spot;
  c.stream_segment(exit, spot);
  const Vec3 dir = (spot - exit).normalized();
  // A restricted point 150 mm beyond the spot on the stream's line: the spot is 150 mm away, the jet hits it.
  const std::vector<MapPoint> pts{(spot + 0.15 * dir).cast<float>()};
  MapConfig mc;
  mc.max_points = 4;
  OccupancyMap restricted(mc);
  REQUIRE(restricted.load(pts).status == Status::Ok);
  StepInput in;
  in.targets.point = spot;
  const StepOutput& o = c.step(in, nullptr, &restricted);
  CHECK(o.stream_restricted_distance < 0.01);
  // The negative control: judged to the spot only, the same point is 150 mm away.
  cfg.restricted_watch_reach = 0.0;
  Controller c0(cfg);
  CHECK(c0.step(in, nullptr, &restricted).stream_restricted_distance == Approx(0.15).margin(2e-3));
}

namespace {
// The stream (exit → spot) of frames computed by FK at q, by hand: (3.26)'s n_e from frame ee−1 to ee.
void stream_at(const ControllerConfig& cfg, const JointVec& q, Vec3& exit, Vec3& spot) {
  FrameSet fs{};
  REQUIRE(forward_kinematics(cfg.model, q, fs) == Status::Ok);
  const int ee = cfg.model.end_effector_frame;
  spot = fs[ee].p;
  exit = spot - q[kJoints - 1] * (fs[ee].p - fs[ee - 1].p).normalized();
}
}  // namespace

namespace {
// The interlock's watch ray at q (Controller::watch_ray): exit → spot, carried on to restricted_watch_reach.
void watch_ray_at(const ControllerConfig& cfg, const JointVec& q, Vec3& exit, Vec3& end) {
  stream_at(cfg, q, exit, end);
  const double q7 = q[kJoints - 1];
  if (cfg.restricted_watch_reach > q7) end = exit + (cfg.restricted_watch_reach / q7) * (end - exit);
}
}  // namespace

TEST_CASE("stream check at the reported arm pose: its distance less how far the ray can move in the joints' excursion") {
  ControllerConfig cfg;
  cfg.vf2.stream.enabled = false;
  cfg.restricted_watch_radius = 0.3;
  Controller c(cfg);
  StepInput in;
  Vec3 exit, spot;
  c.stream_segment(exit, spot);
  in.targets.point = spot;
  const std::vector<MapPoint> none{(spot + Vec3(0.0, 0.0, 5.0)).cast<float>()};
  MapConfig mc;
  mc.max_points = 4;
  OccupancyMap restricted(mc);
  REQUIRE(restricted.load(none).status == Status::Ok);
  REQUIRE(c.step(in, nullptr, &restricted).restricted_checked);
  const JointVec q_cmd = c.robot().state().q;
  // Campaign seed 503's shape: the arm was reported at q_rep; the command is 0.02 rad on J1 one way, but the
  // target that reached the robot before the reply came late is 0.1 rad the other way — the arm is on its way
  // there. A restricted point lies 10 mm beside the stream half way to that target.
  JointVec q_rep = q_cmd;
  q_rep[0] -= 0.02;
  JointVec q_mid = q_rep;
  q_mid[0] -= 0.05;
  Vec3 e_mid, s_mid;
  watch_ray_at(cfg, q_mid, e_mid, s_mid);
  const std::vector<MapPoint> pts{(s_mid + Vec3(0.0, 0.0, 0.01)).cast<float>()};
  REQUIRE(restricted.load(pts).status == Status::Ok);
  double nearest_on_way = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 20; ++k) {
    JointVec q = q_rep;
    q[0] -= 0.005 * k;
    Vec3 e, s;
    watch_ray_at(cfg, q, e, s);
    nearest_on_way = std::min(nearest_on_way, brute(pts, e, s));
  }
  REQUIRE(nearest_on_way < 0.0105);
  // No excursion: exactly the reported ray's distance (the arm is where it said).
  Vec3 e_rep, s_rep;
  watch_ray_at(cfg, q_rep, e_rep, s_rep);
  CHECK(c.measured_stream_restricted_distance(q_rep, JointVec::Zero(), restricted) ==
        Approx(brute(pts, e_rep, s_rep)).epsilon(1e-9));
  // The excursion up to the target on the wire (0.1 rad on J1): the reported distance less
  // 0.1 · r / (1 − 2 · 0.1), r the larger distance of the ray's ends from J1's axis origin — by hand from FK.
  JointVec excursion = JointVec::Zero();
  excursion[0] = 0.1;
  FrameSet fs{};
  REQUIRE(forward_kinematics(cfg.model, q_rep, fs) == Status::Ok);
  const int k1 = cfg.model.joint_frame[0];
  REQUIRE(cfg.model.frames[static_cast<std::size_t>(k1 - 1)].slot == JointSlot::Theta);
  const Vec3 o1 = fs[k1 - 1].p;
  const double lag = 0.1 * std::max((e_rep - o1).norm(), (s_rep - o1).norm()) / (1.0 - 0.2);
  const double bound = c.measured_stream_restricted_distance(q_rep, excursion, restricted);
  CHECK(bound == Approx(brute(pts, e_rep, s_rep) - lag).epsilon(1e-9));
  CHECK(bound <= nearest_on_way);  // a bound for every pose on the way to that target
  // The negative control: the excursion to the command alone (0.02 rad, what judging "between the report and
  // the command" allows) is not a bound for where the arm really goes.
  JointVec to_command = JointVec::Zero();
  to_command[0] = 0.02;
  CHECK(c.measured_stream_restricted_distance(q_rep, to_command, restricted) > nearest_on_way + 0.01);
  // Every joint moving: any pose inside the excursion box keeps its ray at least the bound away.
  JointVec box = JointVec::Constant(0.02);
  const double bound_box = c.measured_stream_restricted_distance(q_rep, box, restricted);
  REQUIRE(std::isfinite(bound_box));
  std::uint32_t lcg = 12345u;
  const auto unit = [&lcg]() { lcg = lcg * 1664525u + 1013904223u; return static_cast<double>(lcg >> 8) / 16777216.0; };
  double worst = std::numeric_limits<double>::infinity();
  for (int n = 0; n < 2000; ++n) {
    JointVec q = q_rep;
    for (int jj = 0; jj < kJoints - 1; ++jj) q[jj] += (2.0 * unit() - 1.0) * box[jj];
    Vec3 e, s;
    watch_ray_at(cfg, q, e, s);
    worst = std::min(worst, brute(pts, e, s));
  }
  CHECK(worst >= bound_box);
  // Not a pose, or an excursion too large for the bound (Σ ≥ 0.25 rad): NaN (the valve stays shut as "not
  // measured"); nothing near: infinity.
  JointVec bad = q_cmd;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  CHECK(std::isnan(c.measured_stream_restricted_distance(bad, excursion, restricted)));
  CHECK(std::isnan(c.measured_stream_restricted_distance(q_rep, JointVec::Constant(0.05), restricted)));
  const std::vector<MapPoint> far{(s_mid + Vec3(0.0, 0.0, 2.0)).cast<float>()};
  REQUIRE(restricted.load(far).status == Status::Ok);
  CHECK(std::isinf(c.measured_stream_restricted_distance(q_rep, excursion, restricted)));
}

TEST_CASE("stream field: bad parameters are refused at construction with the numbers") {
  ControllerConfig cfg;
  cfg.vf2.stream.d_min = 0.2;
  cfg.vf2.stream.d_max = 0.1;
  CHECK_THROWS_WITH(Controller(cfg), Catch::Contains("stream field needs 0 ≤ d_min < d_max") &&
                                         Catch::Contains("d_min 200.00 mm, d_max 100.00 mm"));
}

TEST_CASE("blast-valve interlock: shut inside the clearance, open again only past the hysteresis") {
  BlastInterlock g(BlastInterlockConfig{true, 0.05, 0.02, 0.5});
  auto at = [&](double d) { return g.step(BlastInterlockInput{true, true, d}, true); };
  CHECK(at(0.10));         // clear
  CHECK(at(0.0501));       // just outside
  CHECK_FALSE(at(0.0499)); // inside: shut, this tick
  CHECK(g.trips() == 1);
  CHECK_FALSE(at(0.06));   // in the hysteresis band: still shut
  CHECK_FALSE(at(0.0699));
  CHECK(at(0.07));         // clear by the margin
  CHECK(at(0.06));         // the band from outside: open
  CHECK_FALSE(at(0.01));
  CHECK(g.trips() == 2);
  CHECK(g.blocked_ticks() == 4);
}

TEST_CASE("blast-valve interlock: not measured is shut, no restricted map is open, disabled is open") {
  BlastInterlock g;
  CHECK_FALSE(g.step(BlastInterlockInput{true, false, 1.0}, true));  // distance not of this pose
  CHECK_FALSE(g.step(BlastInterlockInput{true, true, std::nan("")}, true));
  CHECK(g.step(BlastInterlockInput{false, false, 0.0}, true));       // nothing restricted loaded
  BlastInterlock off(BlastInterlockConfig{false, 0.05, 0.02, 0.5});
  CHECK(off.step(BlastInterlockInput{true, true, 0.0}, true));        // the negative control: disabled
  // A valve the supervisor does not request is not counted as held shut.
  BlastInterlock g2;
  CHECK_FALSE(g2.step(BlastInterlockInput{true, true, 0.0}, false));
  CHECK(g2.blocked_ticks() == 0);
  CHECK(g2.trips() == 1);
}
