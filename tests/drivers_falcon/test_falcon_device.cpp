// FalconDevice against MockFalcon at 1 kHz on simulated time: homing and LEDs, position and
// force through the real packets, lifecycle, lost device within 2 ms, and injected faults.
#include "falcon_rig.hpp"

#include <algorithm>
#include <cmath>

#include "vf2/hal/falcon_kinematics.hpp"

using namespace falcon_test;
using vf2::Vec3;
using vf2::hal::HapticCommand;
using vf2::hal::HapticResult;
using vf2::hal::HapticState;
using vf2::mocks::MockFalcon;
namespace fk = vf2::hal::falcon;

namespace {
// Worst-case position error of half an encoder count on every motor: |Δp_i| ≤ Σ_j |J_ij|·½·count.
Vec3 quantisation_bound(const Vec3& p_device) {
  vf2::Mat3 J;
  REQUIRE(fk::jacobian(fk::device_to_kinematic(p_device), J) == fk::KinStatus::Ok);
  const double half_count = 0.5 * fk::kArmDegPerCount * vf2::kDegToRad;
  return J.cwiseAbs() * Vec3::Constant(half_count);
}

// The largest position error an encoder error the plausibility filter lets through can cause: every motor
// off by up to `counts` (a box in count space, whose image's largest norm is at a vertex), + quantisation.
double plausibility_error_bound(const Vec3& p_device, std::int64_t counts) {
  vf2::Mat3 J;
  REQUIRE(fk::jacobian(fk::device_to_kinematic(p_device), J) == fk::KinStatus::Ok);
  const double rad = static_cast<double>(counts) * fk::kArmDegPerCount * vf2::kDegToRad;
  double worst = 0.0;
  for (int m = 0; m < 8; ++m) {
    const Vec3 s((m & 1) ? 1.0 : -1.0, (m & 2) ? 1.0 : -1.0, (m & 4) ? 1.0 : -1.0);
    worst = std::max(worst, (J * s).norm() * rad);
  }
  return worst + 1e-4;
}

Rig& ready(Rig& rig) {
  REQUIRE(rig.configure() == HapticResult::Ok);
  REQUIRE(rig.dev->activate(rig.now) == HapticResult::Ok);
  return rig;
}
}  // namespace

TEST_CASE("Capabilities describe a 3-DOF device with homing and the Fig. 5.10 capacity", "[falcon][device]") {
  Rig rig(true);
  const auto c = rig.dev->capabilities();
  REQUIRE_FALSE(c.has_orientation);
  REQUIRE_FALSE(c.has_torque);
  REQUIRE(c.has_velocity);
  REQUIRE(c.needs_homing);
  REQUIRE(c.button_count == 4);
  REQUIRE(c.max_force_n.x() == Approx(0.7 * 9.80665));
  REQUIRE(c.max_force_n.z() == Approx(1.8 * 9.80665));
  REQUIRE(c.workspace_max_m.x() == Approx(0.040));
}

TEST_CASE("Lifecycle: calls out of order are refused", "[falcon][device]") {
  Rig rig(true);
  vf2::hal::HapticSample s;
  REQUIRE(rig.dev->read(0, s) == HapticResult::WrongState);
  REQUIRE(rig.dev->write(0, {}) == HapticResult::WrongState);
  REQUIRE(rig.dev->activate(0) == HapticResult::WrongState);
  REQUIRE(rig.configure() == HapticResult::Ok);
  REQUIRE(rig.dev->configure(rig.now) == HapticResult::WrongState);
  REQUIRE(rig.dev->activate(rig.now) == HapticResult::Ok);
  REQUIRE(rig.dev->state() == HapticState::Active);
  REQUIRE(rig.dev->deactivate(rig.now) == HapticResult::Ok);
  REQUIRE(rig.dev->state() == HapticState::Inactive);
  REQUIRE(rig.dev->deactivate(rig.now) == HapticResult::Ok);
  REQUIRE(rig.dev->state() == HapticState::Unconfigured);
  REQUIRE_FALSE(rig.link.is_open());
}

TEST_CASE("Homing: homing bit and red LED, no force until all three motors are homed, then green",
          "[falcon][device][homing]") {
  Rig rig(true);
  ready(rig);
  const HapticCommand push{Vec3(0, 0, 3.0), Vec3::Zero()};
  for (int k = 0; k < 20; ++k) {
    const auto t = rig.tick(push);
    REQUIRE(t.read == HapticResult::Ok);
    REQUIRE_FALSE(t.sample.homed);
  }
  REQUIRE(rig.mock.homing_requested());
  REQUIRE(rig.mock.leds() == fk::kLedRed);
  REQUIRE(rig.mock.motor_commands() == std::array<std::int16_t, 3>{0, 0, 0});
  REQUIRE(rig.mock.cartesian_force().norm() == 0.0);

  // The operator pulls the grip out through the index marks and pushes it back.
  const Vec3 start = rig.mock.grip_position();
  bool homed_seen = false;
  for (int k = 0; k <= 80; ++k) {
    const double s = k <= 40 ? k / 40.0 : (80 - k) / 40.0;
    REQUIRE(rig.mock.set_grip_position(start + s * Vec3(0, 0, 0.036)));
    const auto t = rig.tick(push);
    REQUIRE(t.read == HapticResult::Ok);
    homed_seen = homed_seen || t.sample.homed;
  }
  rig.tick(push);
  const auto t = rig.tick(push);
  REQUIRE(homed_seen);
  REQUIRE(t.sample.homed);
  REQUIRE(rig.mock.homed_mask() == fk::kAllMotorsHomed);
  REQUIRE_FALSE(rig.mock.homing_requested());
  REQUIRE(rig.mock.leds() == fk::kLedGreen);
  REQUIRE(rig.mock.cartesian_force().z() == Approx(3.0).margin(0.05));
}

TEST_CASE("Homing not required: forces flow at once", "[falcon][device][homing]") {
  Rig rig(true);
  rig.reconfigure([](vf2::config::FalconConfig& c) { c.homing.required = false; });
  ready(rig);
  rig.tick({Vec3(1.0, 0, 0), Vec3::Zero()});
  rig.tick({Vec3(1.0, 0, 0), Vec3::Zero()});
  REQUIRE_FALSE(rig.mock.homing_requested());
  REQUIRE(rig.mock.leds() == fk::kLedGreen);
  REQUIRE(rig.mock.cartesian_force().norm() > 0.5);
}

TEST_CASE("After homing the driver's position follows the mock's grip within half a count",
          "[falcon][device]") {
  Rig rig(true);
  ready(rig);
  rig.home();
  const double h = fk::kWorkspaceHalfSide;
  double worst = 0.0;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) {
        const Vec3 p(-h + h * i / 2.0, -h + h * j / 2.0, -h + h * k / 2.0);
        REQUIRE(rig.mock.set_grip_position(p));
        rig.tick();  // still the old position
        rig.tick();  // the jump (up to 80 mm between rows) …
        const auto t = rig.tick();  // … confirmed
        REQUIRE(t.read == HapticResult::Ok);
        REQUIRE(t.sample.fresh);
        const Vec3 err = (t.sample.position_m - p).cwiseAbs();
        const Vec3 bound = quantisation_bound(p);
        INFO("p " << p.transpose() << " err " << err.transpose() << " bound " << bound.transpose());
        REQUIRE((err.array() <= bound.array() + 1e-12).all());
        worst = std::max(worst, err.maxCoeff());
      }
  // Resolution check against the thesis's ≥ 400 dpi (0.0635 mm).
  REQUIRE(worst < 0.0635e-3);
}

TEST_CASE("Commanded force reaches the grip through τ = Jᵀ F and back through the Jacobian", "[falcon][device]") {
  Rig rig(true);
  ready(rig);
  rig.home();
  const std::array<Vec3, 5> forces{Vec3(2, 0, 0), Vec3(0, -3, 0), Vec3(0, 0, 8), Vec3(-1.5, 2.5, -4), Vec3(0, 0, 0)};
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(0.03, -0.02, 0.01), Vec3(-0.035, 0.035, -0.03)}) {
    REQUIRE(rig.mock.set_grip_position(p));
    for (int k = 0; k < 3; ++k) rig.tick();  // a jump this large is believed once confirmed
    for (const Vec3& f : forces) {
      rig.tick({f, Vec3::Zero()});
      INFO("p " << p.transpose() << " F " << f.transpose() << " felt " << rig.mock.cartesian_force().transpose());
      REQUIRE((rig.mock.cartesian_force() - f).norm() < 0.01 * f.norm() + 0.01);
    }
  }
}

TEST_CASE("Forces are clamped to the configured capacity per axis, NaN commands give zero force",
          "[falcon][device]") {
  Rig rig(true);
  ready(rig);
  rig.home();
  rig.tick({Vec3(100, -100, 100), Vec3::Zero()});
  const Vec3 felt = rig.mock.cartesian_force();
  REQUIRE(felt.x() == Approx(0.7 * 9.80665).epsilon(0.01));
  REQUIRE(felt.y() == Approx(-0.7 * 9.80665).epsilon(0.01));
  REQUIRE(felt.z() == Approx(1.8 * 9.80665).epsilon(0.01));
  const auto t = rig.tick({Vec3(std::nan(""), 0, 0), Vec3::Zero()});
  REQUIRE(t.write == HapticResult::InvalidCommand);
  REQUIRE(rig.mock.motor_commands() == std::array<std::int16_t, 3>{0, 0, 0});
  REQUIRE(rig.dev->state() == HapticState::Active);
}

TEST_CASE("Buttons and velocity estimate", "[falcon][device]") {
  Rig rig(true);
  ready(rig);
  rig.home();
  rig.mock.set_buttons(0x5);
  rig.tick();
  REQUIRE(rig.tick().sample.buttons == 0x5);
  // Constant velocity 0.1 m/s along x: the low-pass estimate settles on it.
  rig.mock.set_script([t0 = rig.now](Nanoseconds t) { return Vec3(-0.02 + 0.1 * static_cast<double>(t - t0) * 1e-9, 0, 0); });
  Vec3 v = Vec3::Zero();
  for (int k = 0; k < 300; ++k) v = rig.tick().sample.velocity_mps;
  REQUIRE(v.x() == Approx(0.1).epsilon(0.05));
  REQUIRE(std::abs(v.y()) < 0.01);
}

TEST_CASE("A late packet is tolerated, the value is held and counted", "[falcon][device][lost]") {
  Rig rig(true);
  ready(rig);
  rig.tick();
  rig.tick();
  rig.mock.faults().skip_next_replies = 1;
  rig.tick();                 // this tick's packet goes unanswered
  const auto late = rig.tick();
  REQUIRE(late.read == HapticResult::Ok);
  REQUIRE_FALSE(late.sample.fresh);
  const auto next = rig.tick();
  REQUIRE(next.read == HapticResult::Ok);
  REQUIRE(next.sample.fresh);
  REQUIRE(next.sample.health.late_reads >= 1);
  REQUIRE(rig.dev->state() == HapticState::Active);
}

TEST_CASE("Unplug is reported within 2 ms (simulated time)", "[falcon][device][lost]") {
  for (const Nanoseconds period : {kMs, 250 * kUs}) {
    Rig rig(true);
    ready(rig);
    for (int k = 0; k < 10; ++k) rig.tick({}, period);
    const Nanoseconds unplugged_at = rig.now;
    rig.mock.unplug();
    HapticResult r = HapticResult::Ok;
    while (r == HapticResult::Ok && rig.now < unplugged_at + 100 * kMs) r = rig.tick({}, period).read;
    REQUIRE(r == HapticResult::DeviceLost);
    INFO("period " << period << " ns, detected after " << rig.dev->lost_at() - unplugged_at << " ns");
    REQUIRE(rig.dev->lost_at() - unplugged_at <= 2 * kMs);
    REQUIRE(rig.dev->state() == HapticState::Fault);
    REQUIRE(std::string(rig.dev->last_error()).find("unplugged") != std::string::npos);
  }
}

TEST_CASE("A device gone silent is reported 2 ms after its last valid packet", "[falcon][device][lost]") {
  Rig rig(true);
  ready(rig);
  for (int k = 0; k < 10; ++k) rig.tick();
  rig.mock.faults().skip_next_replies = 1'000'000;
  Nanoseconds last_valid = 0;
  HapticResult r = HapticResult::Ok;
  while (r == HapticResult::Ok) {
    const auto t = rig.tick();
    r = t.read;
    if (r == HapticResult::Ok && t.sample.fresh) last_valid = t.sample.stamp_ns;
  }
  REQUIRE(r == HapticResult::DeviceLost);
  REQUIRE(rig.dev->lost_at() - last_valid == 2 * kMs);
}

TEST_CASE("A host that sends nothing loses the device after 2 ms, and the error says the host was silent",
          "[falcon][device][lost]") {
  // Regression (table-5-8-hfsc bring-up): configure → Inactive, activate() on the next tick, the first
  // write() only one tick later. The Falcon answers only what it receives, so the read 2 ms after the
  // probe reply found nothing and reported "unplugged, powered off, or sending garbage", which sent the
  // diagnosis the wrong way. Same DeviceLost (no fresh position is no fresh position), true message.
  Rig rig(true);
  REQUIRE(rig.configure() == HapticResult::Ok);
  REQUIRE(rig.dev->state() == HapticState::Inactive);
  const Nanoseconds configured_at = rig.now;
  rig.mock.step(rig.now);
  rig.now += kMs;
  REQUIRE(rig.dev->activate(rig.now) == HapticResult::Ok);  // no write() on this tick
  rig.mock.step(rig.now);
  rig.now += kMs;
  vf2::hal::HapticSample s;
  HapticResult r = rig.dev->read(rig.now, s);
  if (r == HapticResult::Ok) {  // the probe's reply may be stamped a little later than configure()
    rig.mock.step(rig.now);
    rig.now += kMs;
    r = rig.dev->read(rig.now, s);
  }
  REQUIRE(r == HapticResult::DeviceLost);
  REQUIRE(rig.now - configured_at <= 4 * kMs);
  const std::string msg = rig.dev->last_error();
  INFO(msg);
  REQUIRE(msg.find("the host sent it no packet") != std::string::npos);
  REQUIRE(msg.find("unplugged") == std::string::npos);

  // The same bring-up with the write on the activation tick (as ControlApp does) keeps the device.
  Rig ok(true);
  REQUIRE(ok.configure() == HapticResult::Ok);
  ok.mock.step(ok.now);
  ok.now += kMs;
  REQUIRE(ok.dev->activate(ok.now) == HapticResult::Ok);
  REQUIRE(ok.dev->write(ok.now, HapticCommand{}) == HapticResult::Ok);
  ok.mock.step(ok.now);
  ok.now += kMs;
  for (int k = 0; k < 20; ++k) REQUIRE(ok.tick().read == HapticResult::Ok);
  REQUIRE(ok.dev->state() == HapticState::Active);
}

TEST_CASE("A device sending garbage is reported lost within 2 ms and the bad packets are counted",
          "[falcon][device][lost]") {
  Rig rig(true);
  ready(rig);
  for (int k = 0; k < 5; ++k) rig.tick();
  rig.mock.faults().corrupt_probability = 1.0;  // every byte has a bit flipped
  Nanoseconds last_valid = 0;
  vf2::hal::HapticHealth health;
  HapticResult r = HapticResult::Ok;
  while (r == HapticResult::Ok) {
    const auto t = rig.tick();
    r = t.read;
    if (r == HapticResult::Ok) {
      health = t.sample.health;
      if (t.sample.fresh) last_valid = t.sample.stamp_ns;
    }
  }
  REQUIRE(r == HapticResult::DeviceLost);
  REQUIRE(rig.dev->lost_at() - last_valid <= 2 * kMs);
  REQUIRE(health.bad_packets + health.discarded_bytes > 0);
  REQUIRE(std::string(rig.dev->last_error()).find("no valid packet") != std::string::npos);
}

TEST_CASE("Injected faults: dropped, corrupted, truncated and garbage bytes are survived and counted",
          "[falcon][device][faults]") {
  Rig rig(true);
  ready(rig);
  rig.home();
  REQUIRE(rig.mock.set_grip_position(Vec3(0.01, 0.02, -0.01)));
  rig.tick();
  auto healthy = [&]() {
    rig.tick();
    const auto t = rig.tick();
    REQUIRE(t.read == HapticResult::Ok);
    REQUIRE(t.sample.fresh);
    REQUIRE((t.sample.position_m - Vec3(0.01, 0.02, -0.01)).norm() < 1e-4);
    return t.sample.health;
  };
  const auto h0 = healthy();
  SECTION("drop: the head of a packet lost, its tail is discarded as garbage") {
    rig.mock.faults().drop_next_bytes = 5;
    rig.tick();
    rig.tick();
    const auto h = healthy();
    REQUIRE(h.discarded_bytes == h0.discarded_bytes + 11);
  }
  SECTION("drop: the closing '>' lost, the frame breaks at the next '<'") {
    rig.mock.faults().truncate_next_replies = 1;
    rig.mock.faults().truncate_keep_bytes = 15;
    rig.tick();
    const auto h = healthy();
    REQUIRE(h.bad_packets == h0.bad_packets + 1);
  }
  SECTION("corrupt: a data byte turned invalid is a bad packet") {
    rig.mock.faults().corrupt_next_bytes = 1;  // flips 0x20 of the '<' → 0x1C: the packet has no start
    rig.tick();
    rig.tick();
    const auto h = healthy();
    REQUIRE(h.discarded_bytes > h0.discarded_bytes);
  }
  SECTION("truncate: one short reply is a late packet, not a loss") {
    rig.mock.faults().truncate_next_replies = 1;
    rig.tick();
    rig.tick();
    const auto h = healthy();
    REQUIRE(h.bad_packets == h0.bad_packets + 1);
    REQUIRE(h.late_reads >= h0.late_reads + 1);
  }
  SECTION("truncate: two short replies in a row leave 2 ms without a valid packet: lost") {
    rig.mock.faults().truncate_next_replies = 2;
    HapticResult r = HapticResult::Ok;
    for (int k = 0; k < 5 && r == HapticResult::Ok; ++k) r = rig.tick().read;
    REQUIRE(r == HapticResult::DeviceLost);
  }
  SECTION("garbage between packets") {
    const std::array<std::uint8_t, 7> junk{0x00, '>', 0xFF, 'A', 'B', 0x3C, 0x41};
    rig.mock.inject_bytes(junk, rig.now);
    rig.tick();
    const auto h = healthy();
    REQUIRE(h.discarded_bytes >= h0.discarded_bytes + 4);
    REQUIRE(h.bad_packets >= h0.bad_packets + 1);  // the stray '<' opened a frame the next '<' broke
  }
  SECTION("sparse random drops and corruption (0.05 % per byte, fixed seed) over 2 s: survived, counted") {
    rig.mock.faults().drop_probability = 0.0005;
    rig.mock.faults().corrupt_probability = 0.0005;
    // What a decodable corruption can move the position by: every motor off by ≤ max_counts_per_ms (the
    // default 280 accepts 3 m/s over the workspace: 19.6 mm here; the old 64 bounded it to 4.5 mm). The
    // core's device guard (3 m/s·dt + 2 mm per tick) refuses such a step as a position jump.
    const double bound = plausibility_error_bound(Vec3(0.01, 0.02, -0.01), rig.cfg.io.max_counts_per_ms);
    REQUIRE(bound == Approx(0.0197).margin(2e-4));
    int fresh = 0;
    int off = 0;
    for (int k = 0; k < 2000; ++k) {
      const auto t = rig.tick();
      REQUIRE(t.read == HapticResult::Ok);
      if (t.sample.fresh) {
        ++fresh;
        const double err = (t.sample.position_m - Vec3(0.01, 0.02, -0.01)).norm();
        REQUIRE(err < bound);    // a low-nibble flip can pass (no checksum), a gross one cannot
        if (err > 1e-4) ++off;
      }
    }
    REQUIRE(fresh > 1900);
    REQUIRE(off < 10);
    REQUIRE(rig.dev->state() == HapticState::Active);
    const auto h = healthy();
    REQUIRE(h.bad_packets + h.discarded_bytes > h0.bad_packets + h0.discarded_bytes);
  }
  SECTION("dense random bit flips (2 % per byte): bounded position error until reported lost") {
    // Without a checksum a low-nibble flip can decode; the plausibility filter bounds what passes
    // to max_counts_per_ms per motor (280 counts ≈ 0.18 rad: ≤ 19.6 mm here), and gross jumps never pass.
    const double bound = plausibility_error_bound(Vec3(0.01, 0.02, -0.01), rig.cfg.io.max_counts_per_ms);
    rig.mock.faults().drop_probability = 0.02;
    rig.mock.faults().corrupt_probability = 0.02;
    HapticResult r = HapticResult::Ok;
    double worst = 0.0;
    for (int k = 0; k < 5000 && r == HapticResult::Ok; ++k) {
      const auto t = rig.tick();
      r = t.read;
      if (r == HapticResult::Ok && t.sample.fresh)
        worst = std::max(worst, (t.sample.position_m - Vec3(0.01, 0.02, -0.01)).norm());
    }
    INFO("worst accepted error " << worst * 1e3 << " mm, bound " << bound * 1e3 << " mm");
    REQUIRE(worst < bound);
    REQUIRE(r == HapticResult::DeviceLost);
  }
  SECTION("an implausible encoder jump (a high-nibble flip) is rejected and counted") {
    vf2::hal::falcon::DevicePacket fake;
    fake.encoder = rig.mock.reported_encoders();
    fake.encoder[1] = static_cast<std::int16_t>(fake.encoder[1] + 4096);
    fake.homed = rig.mock.homed_mask();
    const auto bytes = vf2::hal::falcon::encode(fake);
    rig.mock.inject_bytes(bytes, rig.now);
    const auto t = rig.tick();  // reads the injected packet and the genuine one after it
    REQUIRE(t.read == HapticResult::Ok);
    REQUIRE((t.sample.position_m - Vec3(0.01, 0.02, -0.01)).norm() < 1e-4);
    const auto h = healthy();
    REQUIRE(h.bad_packets == h0.bad_packets + 1);
  }
  SECTION("a genuinely fast move is accepted once the next packet confirms it") {
    const Vec3 far(-0.02, -0.02, 0.03);
    REQUIRE(rig.mock.set_grip_position(far));  // 58 mm in one millisecond
    rig.tick();
    const auto first = rig.tick();
    REQUIRE(first.read == HapticResult::Ok);
    REQUIRE_FALSE(first.sample.fresh);  // the jump alone is not believed …
    const auto second = rig.tick();
    REQUIRE(second.read == HapticResult::Ok);
    REQUIRE(second.sample.fresh);       // … its confirmation is
    REQUIRE((second.sample.position_m - far).norm() < 1e-4);
    REQUIRE(rig.mock.set_grip_position(Vec3(0.01, 0.02, -0.01)));
    rig.tick();
    rig.tick();
  }
  SECTION("a reply delayed by most of a tick is a late packet, tolerated") {
    rig.mock.faults().reply_delay_ns = 900 * kUs;
    for (int k = 0; k < 50; ++k) REQUIRE(rig.tick().read == HapticResult::Ok);
    REQUIRE(healthy().packets_received > h0.packets_received + 45);
  }
  SECTION("delay beyond the lost timeout is a lost device") {
    rig.mock.faults().reply_delay_ns = 5 * kMs;
    HapticResult r = HapticResult::Ok;
    for (int k = 0; k < 50 && r == HapticResult::Ok; ++k) r = rig.tick().read;
    REQUIRE(r == HapticResult::DeviceLost);
  }
}

TEST_CASE("Replug after a loss: deactivate, configure again (firmware reloaded), home again",
          "[falcon][device][lost]") {
  Rig rig(false);
  ready(rig);
  rig.home();
  REQUIRE(rig.mock.uploads_completed() == 1);
  rig.mock.unplug();
  HapticResult r = HapticResult::Ok;
  while (r == HapticResult::Ok) r = rig.tick().read;
  REQUIRE(r == HapticResult::DeviceLost);
  REQUIRE(rig.dev->write(rig.now, {}) == HapticResult::DeviceLost);
  // Still unplugged: configure reports it.
  REQUIRE(rig.dev->deactivate(rig.now) == HapticResult::Ok);
  REQUIRE(rig.configure() == HapticResult::DeviceNotFound);
  rig.mock.replug(rig.now);
  REQUIRE(rig.dev->deactivate(rig.now) == HapticResult::Ok);
  REQUIRE(rig.configure() == HapticResult::Ok);
  REQUIRE(rig.mock.uploads_completed() == 2);  // the power cycle erased the firmware
  REQUIRE(rig.dev->activate(rig.now) == HapticResult::Ok);
  REQUIRE_FALSE(rig.tick().sample.homed);
  rig.home();
  REQUIRE(rig.tick().sample.homed);
}
