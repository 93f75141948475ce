// Teleop's interaction modes through ControlApp on the sim board (#17): what the grip's buttons make the
// controller do, measured on the robot the mock controller moved (the drivers' $J) — the orientation
// mode of (4.8)–(4.10) and the stream length (J7) set from the device.
#include "sim_rig.hpp"

#include "vf2/core/kinematics.hpp"

using namespace sim_test;

namespace {

constexpr std::uint8_t kEnable = 0x1, kOrientation = 0x2, kStream = 0x4;

// A rig whose grip is where the test puts it (device frame) and whose buttons are the test's.
struct ModeRig {
  // The shipped parameters: the held spot's slope vf2.k_s_held_per_m = 2000 /m makes the attraction's dead
  // zone (|f| < 1 % of K_att below ln(1/(99 ε0))/K_s) 2.3 mm instead of k_s_per_m's 23 mm, so a lock "within
  // a few mm" holds (24 mm drift at 200 /m in the same motion).
  static runtime::AppParams params() { return default_app_params(); }
  explicit ModeRig(const std::string& name) : r(name, 5'000, params()) {
    r.w->script = [this](Nanoseconds now) {
      mocks::MockFalcon& f = r.w->board->falcon_mock();
      if (now < 600 * kMs) f.set_grip_position(Vec3(0, 0, 0.04 * std::sin(kPi * static_cast<double>(now) / 600e6)));
      else (void)f.set_grip_position(grip);
      f.set_buttons(buttons);
    };
  }
  // Moves the grip by `delta` (device frame) at constant speed over `ms`, then holds it `settle_ms`.
  void move(const Vec3& delta, int ms, int settle_ms) {
    const Vec3 from = grip;
    for (int i = 1; i <= ms; ++i) {
      grip = from + delta * (static_cast<double>(i) / ms);
      r.run_ms(1);
    }
    r.run_ms(settle_ms);
  }
  Pose robot() const { return measured_end_effector(*r.w); }
  Rig r;
  Vec3 grip = Vec3::Zero();
  std::uint8_t buttons = kEnable;
};

// A device-frame direction that moves the cursor perpendicular to the current stream axis.
Vec3 sideways(const ModeRig& m) {
  const Vec3 n = m.robot().R.col(2);
  Vec3 side = n.cross(Vec3::UnitZ());
  if (side.norm() < 0.3) side = n.cross(Vec3::UnitY());
  return m.r.w->app->haptic_loop().mapper().rotation().transpose() * side.normalized();
}

double angle_deg(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / kPi; }

}  // namespace

TEST_CASE("Teleop orientation mode (4.8)-(4.10): button 2 locks the spot, the grip tilts the nozzle, the robot follows",
          "[sim][teleop][orientation]") {
  ModeRig m("teleop_orientation");
  m.r.to_teleop();
  m.r.run_ms(500);  // the spot settles on the cursor
  REQUIRE(m.r.w->app->teleop().mode() == runtime::TeleopMode::Position);

  const Pose before = m.robot();
  m.buttons = kEnable | kOrientation;
  m.r.run_ms(2);
  REQUIRE(m.r.w->app->teleop().mode() == runtime::TeleopMode::Orientation);
  REQUIRE(m.r.w->app->haptic_output().orientation_mode);
  const double l_s = m.r.w->app->teleop().stream_length();

  // 8 mm of grip sideways (× k_sc 25 = 200 mm at the nozzle exit) in 2 s.
  m.move(sideways(m) * 0.008, 2000, 1500);
  const Pose tilted = m.robot();
  const double turn = angle_deg(before.R.col(2), tilted.R.col(2));
  const double drift_mm = (tilted.p - before.p).norm() * 1e3;
  INFO("nozzle turn " << turn << " deg, spot drift " << drift_mm << " mm");
  CHECK(turn >= 20.0);       // Position-only control (the old runtime) turns it by ~0°
  CHECK(drift_mm < 5.0);     // the spot stays on its lock
  CHECK(m.r.w->app->teleop().stream_length() == l_s);  // J7 held
  CHECK(m.r.w->app->state() == SafetyState::Teleop);

  // Release: back to position mode without a jump: the spot's target does not step (the cursor takes
  // the spot from where it is; the offset to the grip then decays over offset_decay_s) and neither
  // does the spring force.
  const Vec3 target_before = m.r.w->app->last_targets().point;
  const Vec3 spring_before = m.r.w->app->haptic_output().spring_force_device;
  m.buttons = kEnable;
  m.r.run_ms(2);  // the button's packet, then the tick that reads it
  CHECK(m.r.w->app->teleop().mode() == runtime::TeleopMode::Position);
  const double target_step_mm = (m.r.w->app->last_targets().point - target_before).norm() * 1e3;
  const double spring_step = (m.r.w->app->haptic_output().spring_force_device - spring_before).norm();
  INFO("target step " << target_step_mm << " mm, spring force step " << spring_step << " N at the release");
  CHECK(target_step_mm < 5.0);
  CHECK(spring_step < 0.5);
}

TEST_CASE("Teleop stream length: button 3 and the grip along the stream set J7, spot held, clamped to 100-500 mm",
          "[sim][teleop][stream]") {
  ModeRig m("teleop_stream");
  m.r.to_teleop();
  m.r.run_ms(500);
  const double l0 = m.r.w->app->teleop().stream_length();
  REQUIRE(l0 == Approx(0.25).margin(0.02));
  const Pose before = m.robot();
  const Vec3 back = -(m.r.w->app->haptic_loop().mapper().rotation().transpose() * before.R.col(2));

  // Held button 3, the grip 6 mm back along the stream (150 mm in the world): J7 grows by as much.
  m.buttons = kEnable | kStream;
  m.r.run_ms(2);
  REQUIRE(m.r.w->app->teleop().mode() == runtime::TeleopMode::StreamLength);
  m.move(back * 0.006, 2000, 1500);
  const double l1 = m.r.w->app->teleop().stream_length();
  const double k_sc = m.r.w->app->haptic_loop().mapper().state().k_sc;
  INFO("l_s " << l0 << " -> " << l1 << " m, k_sc " << k_sc);
  CHECK(l1 - l0 == Approx(0.006 * k_sc).margin(0.01));
  CHECK(m.r.w->app->controller().robot().state().q[6] == Approx(l1).margin(0.01));  // J7 follows
  CHECK((m.robot().p - before.p).norm() < 0.005);                                     // spot held

  // Released: the operator's length holds, and J7 with it: position mode moves the spot with J1-J6 while
  // J7 is held at l_s (Targets::hold_stream_length; the thesis's (3.30) would retract it with the spot).
  m.buttons = kEnable;
  m.r.run_ms(300);
  CHECK(m.r.w->app->teleop().mode() == runtime::TeleopMode::Position);
  CHECK(m.r.w->app->last_targets().hold_stream_length);
  const Pose released = m.robot();
  m.move(back * 0.004, 1000, 500);
  CHECK(m.r.w->app->teleop().stream_length() == l1);
  CHECK((m.robot().p - released.p).norm() > 0.05);  // the spot did move back (100 mm of cursor)
  CHECK(m.r.w->app->controller().robot().state().q[6] == Approx(l1).margin(0.005));
  m.buttons = kEnable | kOrientation;
  m.r.run_ms(1500);
  CHECK(m.r.w->app->controller().robot().state().q[6] == Approx(l1).margin(0.01));
  m.buttons = kEnable;
  m.r.run_ms(300);

  // Held again and far back: clamped at 500 mm.
  m.buttons = kEnable | kStream;
  m.r.run_ms(2);
  m.move(back * 0.02, 3000, 500);
  CHECK(m.r.w->app->teleop().stream_length() == 0.5);
  // And far forward: clamped at 100 mm.
  m.move(-back * 0.04, 4000, 500);
  CHECK(m.r.w->app->teleop().stream_length() == 0.1);
}
