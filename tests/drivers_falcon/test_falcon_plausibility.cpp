// The driver's packet plausibility bound (falcon.io.max_counts_per_ms) against the force limiter's
// fastest physical grip motion (haptic.max_device_speed_m_per_s): the worst encoder rate per grip speed
// over the workspace, recomputed here from the inverse kinematics by finite differences (independent of
// the analytic Jacobian and of the constant in falcon_config.hpp), and a grip moving at 3 m/s through
// the worst point in the worst direction, through the real packets.
#include "falcon_rig.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "vf2/core/haptic/force_limits.hpp"
#include "vf2/hal/falcon_kinematics.hpp"

using namespace falcon_test;
using vf2::Vec3;
using vf2::hal::HapticResult;
namespace fk = vf2::hal::falcon;
namespace cfg = vf2::config;

namespace {
constexpr double kRadPerCount = fk::kArmDegPerCount * vf2::kDegToRad;

// ∂θ1_i/∂p by central differences of the closed-form inverse kinematics; false if out of reach.
bool encoder_gradients(const Vec3& p_device, vf2::Mat3& grad) {
  constexpr double h = 1e-7;  // m
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 plus = fk::device_to_kinematic(p_device), minus = plus;
    plus[axis] += h;
    minus[axis] -= h;
    Vec3 tp, tm;
    if (fk::inverse_kinematics(plus, tp) != fk::KinStatus::Ok) return false;
    if (fk::inverse_kinematics(minus, tm) != fk::KinStatus::Ok) return false;
    grad.col(axis) = (tp - tm) / (2 * h);
  }
  return true;
}
// Counts per metre of grip travel in the worst direction, worst leg: max_i ‖∂θ1_i/∂p‖ / (rad per count).
double counts_per_metre(const Vec3& p_device, int* leg = nullptr) {
  vf2::Mat3 g;
  REQUIRE(encoder_gradients(p_device, g));
  double worst = 0.0;
  for (int i = 0; i < 3; ++i)
    if (g.row(i).norm() > worst) {
      worst = g.row(i).norm();
      if (leg != nullptr) *leg = i;
    }
  return worst / kRadPerCount;
}

struct Worst {
  double counts_per_m = 0.0;
  Vec3 at = Vec3::Zero();
};
// The cube's faces on a 0.5 mm grid, then a bounded pattern search around the best point.
Worst worst_over_workspace() {
  const double H = fk::kWorkspaceHalfSide;
  const int n = 161;
  Worst w;
  for (int face = 0; face < 3; ++face)
    for (int side = -1; side <= 1; side += 2)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          Vec3 p;
          p[face] = side * H;
          p[(face + 1) % 3] = -H + 2 * H * i / (n - 1);
          p[(face + 2) % 3] = -H + 2 * H * j / (n - 1);
          const double c = counts_per_metre(p);
          if (c > w.counts_per_m) w = {c, p};
        }
  for (double step = 2.5e-4; step > 1e-7; step *= 0.5)
    for (int round = 0; round < 20; ++round) {
      bool improved = false;
      for (int axis = 0; axis < 3; ++axis)
        for (int s = -1; s <= 1; s += 2) {
          Vec3 p = w.at;
          p[axis] = std::clamp(p[axis] + s * step, -H, H);
          const double c = counts_per_metre(p);
          if (c > w.counts_per_m) {
            w = {c, p};
            improved = true;
          }
        }
      if (!improved) break;
    }
  return w;
}
}  // namespace

TEST_CASE("Falcon plausibility: the worst encoder rate per grip speed over the ±40 mm workspace", "[falcon][plausibility]") {
  const Worst w = worst_over_workspace();
  INFO("worst " << w.counts_per_m << " counts/m at (" << w.at.x() * 1e3 << ", " << w.at.y() * 1e3 << ", "
                << w.at.z() * 1e3 << ") mm");
  // The constant the validator uses is this maximum rounded up (74,495.98 → 74,496).
  CHECK(w.counts_per_m <= cfg::kFalconMaxCountsPerMetre);
  CHECK(cfg::kFalconMaxCountsPerMetre - w.counts_per_m < 0.5);
  // On the face nearest the motors, at one of three points 120° apart (the legs' symmetry):
  // (25.2, −4.8) mm and its rotations (−8.5, 24.2), (−16.7, −19.4).
  CHECK(w.at.z() == Approx(-0.040));
  bool one_of_three = false;
  for (int r = 0; r < 3; ++r) {
    const double a = r * 2.0 * vf2::kPi / 3.0;
    const Vec3 q(0.02519 * std::cos(a) + 0.00477 * std::sin(a), 0.02519 * std::sin(a) - 0.00477 * std::cos(a), -0.040);
    if ((w.at - q).norm() < 3e-4) one_of_three = true;
  }
  CHECK(one_of_three);
  // No interior point is worse (10 mm grid; the conditioning falls toward the faces).
  double interior = 0.0;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int k = -3; k <= 3; ++k) interior = std::max(interior, counts_per_metre(Vec3(i, j, k) * 0.01));
  CHECK(interior < w.counts_per_m);
  // At the device origin: 1/(a·|sin θ3·sin(θ1−θ2)|·rad per count) = 28,623 counts/m (86 counts per ms at 3 m/s).
  CHECK(counts_per_metre(Vec3::Zero()) == Approx(28623.2).epsilon(1e-5));
  // The old default, 64 counts/ms, accepts only (64 − 1)/74.496 = 0.85 m/s at the worst point, 2.2 m/s at the origin.
  CHECK(63.0 / (cfg::kFalconMaxCountsPerMetre * 1e-3) == Approx(0.8457).epsilon(1e-3));
}

namespace {
struct StrokeResult {
  HapticResult read = HapticResult::Ok;  // the first non-Ok read, or Ok
  int ticks = 0;
  int fresh = 0;                 // samples with a new position
  std::uint64_t new_bad = 0;     // bad (incl. implausible) packets during the strokes
  int max_step_counts = 0;       // the largest encoder step between two packets, any motor
  double max_error_m = 0.0;      // fresh sample vs the grip one tick earlier
};

// Ten strokes of 12 mm from `centre` along `dir` and back at `speed` (one packet per 1 ms tick), after
// homing and a slow approach, with the driver's plausibility bound set to `max_counts`.
StrokeResult strokes(std::int64_t max_counts, const Vec3& centre, const Vec3& dir, double speed) {
  Rig rig(true);
  rig.reconfigure([&](cfg::FalconConfig& c) { c.io.max_counts_per_ms = max_counts; });
  REQUIRE(rig.configure() == HapticResult::Ok);
  REQUIRE(rig.dev->activate(rig.now) == HapticResult::Ok);
  rig.home();
  const double half = 0.006;
  const Vec3 start = centre;
  const Vec3 from = rig.mock.grip_position();
  const int approach = static_cast<int>(std::ceil((start - from).norm() / 0.0005));  // 0.5 m/s
  for (int k = 1; k <= approach; ++k) {
    REQUIRE(rig.mock.set_grip_position(from + (start - from) * (static_cast<double>(k) / approach)));
    REQUIRE(rig.tick().read == HapticResult::Ok);
  }
  rig.tick();
  const auto before = rig.tick();
  REQUIRE(before.read == HapticResult::Ok);
  REQUIRE(before.sample.fresh);
  const std::uint64_t bad0 = before.sample.health.bad_packets;

  StrokeResult res;
  const double step = speed * 1e-3;
  const int per_stroke = static_cast<int>(std::lround(2 * half / step));
  auto counts = rig.mock.reported_encoders();
  Vec3 previous_grip = rig.mock.grip_position();
  for (int stroke = 0; stroke < 10 && res.read == HapticResult::Ok; ++stroke)
    for (int k = 1; k <= per_stroke && res.read == HapticResult::Ok; ++k) {
      const double s = (stroke % 2 == 0) ? k * step : 2 * half - k * step;
      // The tick reads the answer to the previous packet (the grip one tick ago), then the mock
      // answers this tick's packet with the new grip position.
      const auto t = rig.tick();
      res.read = t.read;
      if (res.read != HapticResult::Ok) break;
      ++res.ticks;
      if (t.sample.fresh) {
        ++res.fresh;
        res.max_error_m = std::max(res.max_error_m, (t.sample.position_m - previous_grip).norm());
      }
      res.new_bad = t.sample.health.bad_packets - bad0;
      previous_grip = rig.mock.grip_position();
      REQUIRE(rig.mock.set_grip_position(start + s * dir));
      const auto now_counts = rig.mock.reported_encoders();
      for (std::size_t i = 0; i < 3; ++i)
        res.max_step_counts = std::max(res.max_step_counts, std::abs(now_counts[i] - counts[i]));
      counts = now_counts;
    }
  return res;
}
}  // namespace

TEST_CASE("Falcon plausibility: a grip at 3 m/s through the worst point passes the default bound, not the old 64",
          "[falcon][plausibility]") {
  // The worst direction at the worst point: the gradient of the worst leg's arm angle.
  const Vec3 p_worst(0.02519, -0.00477, -0.04000);
  int leg = 0;
  (void)counts_per_metre(p_worst, &leg);
  vf2::Mat3 g;
  REQUIRE(encoder_gradients(p_worst, g));
  // Inward (the worst point is on the face z = −40 mm; beyond the cube the rate grows further).
  Vec3 dir = g.row(leg).transpose().normalized();
  if (dir.z() < 0.0) dir = -dir;
  for (int k = 0; k <= 12; ++k) REQUIRE((p_worst + 1e-3 * k * dir).cwiseAbs().maxCoeff() <= fk::kWorkspaceHalfSide + 1e-9);
  const double v = vf2::haptic::ForceLimitParams{}.max_device_speed_m_per_s;  // haptic.max_device_speed_m_per_s
  REQUIRE(v == 3.0);

  const StrokeResult ok = strokes(cfg::FalconConfig{}.io.max_counts_per_ms, p_worst, dir, v);
  INFO("largest encoder step " << ok.max_step_counts << " counts per ms");
  REQUIRE(ok.read == HapticResult::Ok);
  CHECK(ok.ticks == 40);          // 10 strokes of 12 mm at 3 mm per tick
  CHECK(ok.fresh == ok.ticks);    // every packet accepted
  CHECK(ok.new_bad == 0);
  CHECK(ok.max_error_m < 1e-4);   // and it is the true position (encoder quantisation only)
  // The motion comes near the worst rate (74,496 counts/m · 3 mm = 223.5 counts at the face itself; the
  // first 3 mm inward average 203), and never above the 225 of the rule.
  CHECK(ok.max_step_counts >= 200);
  CHECK(ok.max_step_counts <= cfg::falcon_min_counts_per_ms(v));
  // The tight bound from the rule passes too.
  const StrokeResult tight = strokes(cfg::falcon_min_counts_per_ms(v), p_worst, dir, v);
  CHECK(tight.read == HapticResult::Ok);
  CHECK(tight.fresh == tight.ticks);
  CHECK(tight.new_bad == 0);
  // The old default drops the packets; two in a row exceed the 2 ms lost-device timeout: the operator
  // lost Teleop (the reliability campaign's finding).
  const StrokeResult old = strokes(64, p_worst, dir, v);
  CHECK(old.read == HapticResult::DeviceLost);
}
