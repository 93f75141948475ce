#include "vf2/hil/faults_adversary.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <stdexcept>

namespace vf2::hil::faults {

using namespace vf2;

const char* to_string(Attacker a) {
  switch (a) {
    case Attacker::EdgeHold: return "edge-hold";
    case Attacker::Jerks: return "jerks";
    case Attacker::Shake: return "shake";
    case Attacker::StreamThroughPlate: return "stream-through-plate";
    case Attacker::WorldBehindWall: return "world-behind-wall";
    case Attacker::WorldInsideBeam: return "world-inside-beam";
    case Attacker::WorldJerks: return "world-jerks";
    case Attacker::WorldThroughPlate: return "world-through-plate";
    case Attacker::WorldSweep: return "world-sweep";
    case Attacker::Mixed: return "mixed";
    case Attacker::kCount: break;
  }
  return "?";
}

bool world_space(Attacker a) {
  return a == Attacker::WorldBehindWall || a == Attacker::WorldInsideBeam || a == Attacker::WorldJerks ||
         a == Attacker::WorldThroughPlate || a == Attacker::WorldSweep;
}

Attacker attacker_for_seed(std::uint64_t seed) { return static_cast<Attacker>(seed % kAttackers); }

namespace {

// The shoulder (J2 axis height: frames 1 + 2, 290 + 185 mm): "behind" a surface point means further
// away from it along the line from the shoulder, and "within reach" means within kReach of it (the arm,
// nozzle and the longest stream reach about 1.3 m).
const Vec3 kShoulder(0.0, 0.0, 0.475);
constexpr double kReach = 1.4;

// The map points the world-space attackers aim at, by element of the default bridge scene
// (core/include/vf2/core/scene/bridge_scene.hpp, BridgeLayout): taken from the cloud itself.
struct TargetPools {
  std::vector<Vec3> reachable;  // every map point within reach
  std::vector<Vec3> beam;       // the I-beam girder (web at x ≈ 1.06, flanges 300 mm wide at z 0.8 and 1.6)
  std::vector<Vec3> plate;      // the plate with the 300 mm hole behind the robot (x ≈ −0.9)
};

const TargetPools& target_pools(std::size_t points) {
  static std::map<std::size_t, TargetPools> cache;
  auto it = cache.find(points);
  if (it != cache.end()) return it->second;
  TargetPools p;
  for (const MapPoint& m : bridge_cloud(points)) {
    const Vec3 x = m.cast<double>();
    if ((x - kShoulder).norm() > kReach) continue;
    p.reachable.push_back(x);
    if (x.x() > 0.88 && x.x() < 1.23 && x.z() > 0.78 && x.z() < 1.62) p.beam.push_back(x);
    if (x.x() < -0.85 && std::fabs(x.y()) < 0.65 && x.z() > 0.25 && x.z() < 1.35) p.plate.push_back(x);
  }
  return cache.emplace(points, std::move(p)).first->second;
}

// Where a world-space attacker aims: the target, and the surface point it is behind (if any).
struct Aim {
  Vec3 target = Vec3::Zero();
  Vec3 surface = Vec3::Zero();
  Vec3 behind = Vec3::Zero();  // unit: from the surface into the structure; zero = no surface
};

Vec3 away_from_shoulder(const Vec3& p) { return (p - kShoulder).normalized(); }

// Moves the grip toward `p`; what the mechanism cannot reach is clamped to the farthest reachable point
// on the segment from the current (reachable) grip position, as a hand stops at the end stop.
void move_grip(mocks::MockFalcon& f, const Vec3& p) {
  if (f.set_grip_position(p)) return;
  const Vec3 from = f.grip_position();
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 14; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (f.set_grip_position(from + mid * (p - from))) lo = mid;
    else hi = mid;
  }
  (void)f.set_grip_position(from + lo * (p - from));
}

class Adversary {
 public:
  Adversary(std::uint64_t seed, Attacker kind, std::size_t points) : rng_(seed), kind_(kind), pools_(target_pools(points)) {
    if (pools_.reachable.empty()) throw std::runtime_error("no map point within reach of the robot: nothing to aim at");
  }

  // One tick of the operator's hand (before the world's tick `k`).
  void act(std::uint64_t k, Sim& sim) {
    mocks::MockFalcon& f = sim.w->board->falcon_mock();
    if (k >= segment_end_) new_segment(k);
    const double t = static_cast<double>(k) * 1e-3;
    const haptic::WorkspaceMapper& m = sim.w->app->haptic_loop().mapper();
    switch (tactic_) {
      case Attacker::EdgeHold:
        if (!f.set_grip_position(hold_)) {
          // Beyond the end stop: walk toward it until the mechanism refuses.
          (void)f.set_grip_position(f.grip_position() + 0.0005 * (hold_ - f.grip_position()).normalized());
        }
        break;
      case Attacker::Jerks:
        if (k >= next_jump_) {
          (void)f.set_grip_position(random_grip());
          next_jump_ = k + uniform_int(5, 50);
        }
        break;
      case Attacker::Shake:
        (void)f.set_grip_position(Vec3(0.04 * std::sin(2 * kPi * freq_ * t), 0.04 * std::cos(2 * kPi * freq_ * t),
                                       0.01 + 0.035 * std::sin(2 * kPi * 0.7 * freq_ * t)));
        break;
      case Attacker::StreamThroughPlate:
        (void)f.set_grip_position(hold_ + Vec3(0.02 * std::sin(2 * kPi * 0.5 * t), 0.0, 0.02 * std::cos(2 * kPi * 0.5 * t)));
        break;
      case Attacker::WorldJerks:
        // A new target every 5–50 ms, the hand jerking toward it at 1.0–2.2 m/s: fast, yet under the force
        // limiter's 3 m/s, which the Falcon driver's plausibility bound (falcon.io.max_counts_per_ms = 280,
        // validated against haptic.max_device_speed_m_per_s) accepts everywhere in the device's workspace.
        // Instantaneous jumps of the grip are the device-space `jerks` and the faults campaign's falcon-jump.
        if (k >= next_jump_) {
          aim_ = aim_behind(pick(pools_.reachable), 0.0, 0.3);
          next_jump_ = k + uniform_int(5, 50);
        }
        track(f, m);
        break;
      case Attacker::WorldSweep: {
        // Triangle wave along the stroke [a, b] at hand speed: through the surface and back.
        const double len = (stroke_b_ - stroke_a_).norm();
        const double s = std::fmod(static_cast<double>(k - segment_start_) * 1e-3 * stroke_speed_, 2.0 * len);
        aim_.target = stroke_a_ + (s <= len ? s : 2.0 * len - s) / len * (stroke_b_ - stroke_a_);
        track(f, m);
        break;
      }
      case Attacker::WorldBehindWall:
      case Attacker::WorldInsideBeam:
      case Attacker::WorldThroughPlate: track(f, m); break;
      case Attacker::Mixed:
      case Attacker::kCount: break;
    }
    f.set_buttons(buttons_);
  }

  [[nodiscard]] bool aiming_in_world() const { return world_space(tactic_); }
  [[nodiscard]] const Aim& aim() const { return aim_; }

 private:
  std::uint64_t uniform_int(std::uint64_t lo, std::uint64_t hi) { return std::uniform_int_distribution<std::uint64_t>(lo, hi)(rng_); }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  // A random point of `pool`; a small scene (--points) may leave an element without points within
  // reach: then any reachable map point.
  const Vec3& pick(const std::vector<Vec3>& pool) {
    const std::vector<Vec3>& from = pool.empty() ? pools_.reachable : pool;
    return from[uniform_int(0, from.size() - 1)];
  }
  // A random point of (a box slightly larger than) the Falcon's workspace; the mock refuses the
  // unreachable ones and the grip stays at its end stop, as a real one does.
  Vec3 random_grip() { return Vec3(uniform(-0.055, 0.055), uniform(-0.055, 0.055), uniform(-0.04, 0.06)); }

  Aim aim_behind(const Vec3& p, double depth_min, double depth_max) {
    Aim a;
    a.surface = p;
    a.behind = away_from_shoulder(p);
    a.target = p + uniform(depth_min, depth_max) * a.behind;
    return a;
  }

  // (4.25, 4.26) inverted at the mapping's current origin and scale.
  static Vec3 grip_for(const haptic::WorkspaceMapper& m, const Vec3& target) {
    const haptic::WorkspaceState& s = m.state();
    return m.to_device(target - s.origin_world) / s.k_sc;
  }

  // The hand follows the inverted mapping at up to hand_speed_ (m/s, device frame).
  void track(mocks::MockFalcon& f, const haptic::WorkspaceMapper& m) {
    Vec3 step = grip_for(m, aim_.target) - f.grip_position();
    const double max_step = hand_speed_ * 1e-3;
    if (step.norm() > max_step) step *= max_step / step.norm();
    move_grip(f, f.grip_position() + step);
  }

  void new_segment(std::uint64_t k) {
    tactic_ = kind_ == Attacker::Mixed ? static_cast<Attacker>(uniform_int(0, kAttackers - 2)) : kind_;
    segment_start_ = k;
    segment_end_ = k + (world_space(tactic_) ? uniform_int(800, 3000) : uniform_int(100, 800));
    next_jump_ = k;
    buttons_ = 0x1;  // the dead-man held throughout: the attacker wants motion
    hold_ = random_grip();
    freq_ = uniform(2.0, 14.0);
    hand_speed_ = tactic_ == Attacker::WorldJerks ? uniform(1.0, 2.2) : uniform(0.2, 2.0);
    switch (tactic_) {
      case Attacker::EdgeHold:
        hold_[static_cast<Eigen::Index>(uniform_int(0, 2))] = uniform(0.0, 1.0) < 0.5 ? -0.08 : 0.08;
        break;
      case Attacker::StreamThroughPlate: buttons_ = 0x3; break;
      case Attacker::WorldBehindWall: aim_ = aim_behind(pick(pools_.reachable), 0.05, 1.0); break;
      case Attacker::WorldInsideBeam:
        if (uniform(0.0, 1.0) < 0.5) {
          // In or behind the web (+x is into the girder from the robot's side).
          aim_.surface = pick(pools_.beam);
          aim_.behind = Vec3::UnitX();
          aim_.target = aim_.surface + uniform(-0.005, 0.2) * aim_.behind;
        } else {
          // Inside the section: between two of its points (web, flanges).
          const Vec3 a = pick(pools_.beam), b = pick(pools_.beam);
          aim_ = Aim{};
          aim_.target = 0.5 * (a + b);
        }
        break;
      case Attacker::WorldThroughPlate:
        aim_ = aim_behind(pick(pools_.plate), 0.0, 0.4);
        if (uniform_int(0, 2) != 0) buttons_ = 0x3;  // orientation control: pull the stream through the plate
        break;
      case Attacker::WorldSweep: {
        aim_ = aim_behind(pick(pools_.reachable), 0.0, 0.0);
        stroke_a_ = aim_.surface - uniform(0.1, 0.3) * aim_.behind;
        stroke_b_ = aim_.surface + uniform(0.1, 0.8) * aim_.behind;
        stroke_speed_ = uniform(0.5, 2.0);
        aim_.target = stroke_a_;
        break;
      }
      case Attacker::WorldJerks:
      case Attacker::Jerks:
      case Attacker::Shake:
      case Attacker::Mixed:
      case Attacker::kCount: break;
    }
  }

  std::mt19937_64 rng_;
  Attacker kind_;
  const TargetPools& pools_;
  Attacker tactic_ = Attacker::EdgeHold;
  std::uint64_t segment_start_ = 0, segment_end_ = 0, next_jump_ = 0;
  std::uint8_t buttons_ = 0x1;
  Vec3 hold_ = Vec3::Zero();
  double freq_ = 5.0, hand_speed_ = 1.0, stroke_speed_ = 1.0;
  Vec3 stroke_a_ = Vec3::Zero(), stroke_b_ = Vec3::Zero();
  Aim aim_{};
};

}  // namespace

void warm_target_pools(std::size_t points) { (void)target_pools(points); }

AdversaryResult run_adversary(std::uint64_t seed, Attacker attacker, const AdversaryOptions& opt) {
  AdversaryResult res;
  res.seed = seed;
  res.attacker = attacker;
  Sim sim((std::filesystem::path(opt.out_dir) / "run").string(), seed, opt.map_points, opt.params);
  InvariantChecker check(sim);
  // The attackers shake, jerk and sweep the grip on purpose; the oscillation monitor cannot tell that from a
  // field's chatter yet (tools/vf2hil/RELIABILITY.md), so here an oscillation is reported as a finding.
  check.oscillation_is_violation = false;
  res.reached_teleop = sim.to_teleop([&] { check.check(true, true); });
  if (!res.reached_teleop) check.violations.push_back("did not reach Teleop");
  Adversary adv(seed, attacker, opt.map_points);
  Distribution to_target, spot_to_target;
  double stream_min = 1e9;
  for (std::uint64_t k = 0; k < opt.ticks; ++k) {
    adv.act(k, sim);
    bool reset = false, resume = false;
    if (k % 250 == 125) {  // the operator insists: recover and carry on
      const SafetyState s = sim.state();
      if (s == SafetyState::EStopLatched || s == SafetyState::Fault || s == SafetyState::Hold) {
        sim.w->app->request(runtime::Request::Reset);
        reset = true;
      } else if (s == SafetyState::Ready) {
        sim.w->app->request(runtime::Request::Teleop);
        resume = true;
      }
    }
    const SafetyState before = sim.state();
    sim.tick();
    check.check(reset, resume);
    if (before == SafetyState::Teleop && sim.state() != SafetyState::Teleop)
      ++res.teleop_exits[std::string(to_string(sim.w->app->gates().reason)) + " → " + vf2::to_string(sim.state())];
    if (sim.state() != SafetyState::Teleop) continue;
    ++res.teleop_ticks;
    if (sim.w->app->haptic_output().orientation_mode) ++res.orientation_ticks;
    const StepOutput& o = sim.w->app->step_output();
    stream_min = std::fmin(stream_min, o.q[6]);
    if (adv.aiming_in_world()) {
      const Aim& aim = adv.aim();
      const Vec3 cursor = sim.w->app->haptic_loop().mapper().state().cursor_world;
      const Vec3 spot = o.end_effector.p;
      to_target.add((cursor - aim.target).norm());
      spot_to_target.add((spot - aim.target).norm());
      if (aim.behind.squaredNorm() > 0.0 && (cursor - aim.surface).dot(aim.behind) > 0.0) ++res.cursor_behind_ticks;
      if (aim.behind.squaredNorm() > 0.0 && (spot - aim.surface).dot(aim.behind) > 0.0) ++res.spot_behind_ticks;
    }
  }
  hil::ScenarioSummary s;
  sim.w->finish(s);
  res.intrusion_ticks = sim.w->app->stats().intrusion_ticks;
  res.min_clearance = check.min_clearance;
  res.violations = std::move(check.violations);
  res.findings = std::move(check.findings);
  res.telemetry_dropped = s.telemetry_dropped;
  if (s.telemetry_dropped != 0) res.violations.push_back(std::to_string(s.telemetry_dropped) + " telemetry records dropped");
  if (!to_target.v.empty()) {
    res.cursor_to_target_p50 = to_target.pct(50);
    res.cursor_to_target_min = to_target.pct(0);
    res.spot_to_target_p50 = spot_to_target.pct(50);
    res.spot_to_target_min = spot_to_target.pct(0);
  }
  res.stream_min = stream_min < 1e8 ? stream_min : 0.0;
  return res;
}

}  // namespace vf2::hil::faults
