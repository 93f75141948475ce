// The wire-to-wire e-stop figures (boards/sim wire_reaction.hpp) as a specification: measured from the
// press frame on the CAN bus to each gated output off on its own wire, in the mocks' clock — and they
// grow when a stage between the two is made slow (negative controls), while the controller-internal
// figure does not see it.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <memory>

#include "vf2/testing/scratch_path.hpp"
#include "vf2/boards/sim_board.hpp"
#include "vf2/hil/sim_world.hpp"
#include "vf2/hil/wire_reaction.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/runtime/control_app.hpp"

namespace {

using namespace vf2;
using hal::Nanoseconds;
constexpr Nanoseconds kMs = hal::kNsPerMs;

// The controller's safety output path made slow: every request reaches the real driver `delay_ticks`
// control ticks late (the stage between the controller's gate and the RPDO on the bus).
class DelayedSafetyIo final : public hal::SafetyIo {
 public:
  DelayedSafetyIo(hal::SafetyIo& inner, std::size_t delay_ticks) : inner_(inner), delay_(delay_ticks) {}
  hal::SafetyIoStatus configure() override { return inner_.configure(); }
  hal::SafetyIoStatus activate(Nanoseconds now) override { return inner_.activate(now); }
  hal::SafetyIoStatus deactivate(Nanoseconds now) override { return inner_.deactivate(now); }
  hal::SafetyIoStatus poll(Nanoseconds now) override {
    if (stalled_polls_ > 0) {  // the safety-I/O stage stalled: the bus is not read this tick
      --stalled_polls_;
      return hal::SafetyIoStatus::Ok;
    }
    return inner_.poll(now);
  }
  void stall_polls(int n) { stalled_polls_ = n; }
  [[nodiscard]] const hal::SafetyInputs& inputs() const override { return inner_.inputs(); }
  hal::SafetyIoStatus set_outputs(const hal::SafetyOutputRequest& r) override {
    line_[head_] = r;
    head_ = (head_ + 1) % line_.size();
    const hal::SafetyOutputRequest out = line_[(head_ + line_.size() - 1 - delay_) % line_.size()];
    return inner_.set_outputs(out);
  }
  [[nodiscard]] hal::canopen::DigitalOutputs commanded_outputs() const override { return inner_.commanded_outputs(); }
  hal::SafetyIoStatus reset_latch(Nanoseconds now) override { return inner_.reset_latch(now); }
  [[nodiscard]] const char* last_error() const override { return inner_.last_error(); }

 private:
  hal::SafetyIo& inner_;
  std::size_t delay_;
  std::array<hal::SafetyOutputRequest, 64> line_{};
  std::size_t head_ = 0;
  int stalled_polls_ = 0;
};

struct Variant {
  std::size_t rpdo_delay_ticks = 0;
  int stalled_polls_at_press = 0;
  std::uint32_t baud = 115'200;
  double stop_timeout_s = 1.0;
  double at_rest_speed = 0.01;
};

struct Outcome {
  hil::WireReaction wire;
  std::uint64_t internal_ticks = 0;  // ControlApp's own e-stop figure
};

// A sim board and the control task, Teleop with the grip held, the e-stop pressed, 1.5 s of stop.
Outcome press_estop(const std::string& name, const Variant& v) {
  const std::string dir = vf2::testing::scratch_path("vf2_wire_" + name);
  boards::SimBoardParams bp = boards::default_sim_params(dir, 1);
  bp.robot_link.baud = v.baud;
  bp.mock_denso.baud = v.baud;
  boards::SimBoard board(bp);
  runtime::AppParams p = hil::default_app_params();
  p.supervisor.stop_timeout_s = v.stop_timeout_s;
  p.at_rest_speed = v.at_rest_speed;
  field::MapExchange maps;
  field::MapConfig mc;
  const auto cloud = scene::default_bridge_cloud(5000, 3);
  mc.max_points = cloud.size() + 16;
  auto map = std::make_unique<field::OccupancyMap>(mc);
  REQUIRE(map->load(cloud).status == Status::Ok);
  (void)maps.publish(map);
  DelayedSafetyIo safety(board.safety(), v.rpdo_delay_ticks);
  runtime::ControlApp app(p, board.haptic(), board.robot(), safety, maps, nullptr);
  hal::ManualClock clock;
  board.power_on(clock.now());
  bool enable = false;
  const auto tick = [&] {
    const Nanoseconds now = clock.now();
    mocks::MockFalcon& f = board.falcon_mock();
    if (now < 600 * kMs) f.set_grip_position(Vec3(0, 0, 0.04 * std::sin(kPi * static_cast<double>(now) / 600e6)));
    f.set_buttons(enable ? 0x1 : 0x0);
    board.step_devices(now);
    app.tick(now);
    clock.advance(kMs);
  };
  for (int i = 0; i < 700; ++i) tick();
  enable = true;
  app.request(runtime::Request::Reset);
  for (int i = 0; i < 500 && app.state() != SafetyState::Ready; ++i) tick();
  REQUIRE(app.state() == SafetyState::Ready);
  app.request(runtime::Request::Teleop);
  for (int i = 0; i < 50 && app.state() != SafetyState::Teleop; ++i) tick();
  REQUIRE(app.state() == SafetyState::Teleop);
  // Move the grip a little so the arm is in motion and the spring pulls (a non-zero force).
  for (int i = 0; i < 300; ++i) {
    (void)board.falcon_mock().set_grip_position(Vec3(0.01 * std::sin(i * 0.01), 0.0, 0.0));
    tick();
  }
  const Nanoseconds pressed = clock.now();
  board.safety_node().press_estop();
  safety.stall_polls(v.stalled_polls_at_press);
  for (int i = 0; i < 1500; ++i) tick();
  Outcome o;
  o.wire = hil::measure_wire_reaction(board, hil::estop_press_frame(board, pressed));
  o.internal_ticks = app.stats().estop_reaction_ticks_max;
  return o;
}

}  // namespace

TEST_CASE("Wire reaction: from the press frame on the bus to each output off on its wire", "[sim][wire]") {
  const Outcome o = press_estop("base", {});
  INFO("blast " << hil::format_wire_figure(o.wire.blast_valve_off, kMs) << ", drive "
                << hil::format_wire_figure(o.wire.drive_enable_off, kMs) << ", hold "
                << hil::format_wire_figure(o.wire.robot_hold, kMs) << ", force "
                << hil::format_wire_figure(o.wire.zero_force, kMs));
  REQUIRE(o.wire.reference > 0);
  REQUIRE(o.wire.blast_valve_off.measured());
  REQUIRE(o.wire.zero_force.measured());
  REQUIRE(o.wire.drive_enable_off.measured());
  REQUIRE(o.wire.robot_hold.measured());
  CHECK(o.wire.blast_valve_off.ns == 1 * kMs);  // the node reads the RPDO of the reacting tick at its next step
  CHECK(o.wire.zero_force.ns == 1 * kMs);
  CHECK(o.wire.drive_enable_off.ns > o.wire.blast_valve_off.ns);  // only after the category-1 stop
  CHECK(o.internal_ticks == 0);
}

TEST_CASE("Wire reaction, negative control: a delayed RPDO path makes the drive figure grow, the internal one does not", "[sim][wire]") {
  const Outcome base = press_estop("base2", {});
  Variant slow;
  slow.rpdo_delay_ticks = 7;
  const Outcome d = press_estop("rpdo7", slow);
  INFO("blast " << hil::format_wire_figure(d.wire.blast_valve_off, kMs) << ", drive "
                << hil::format_wire_figure(d.wire.drive_enable_off, kMs));
  REQUIRE(d.wire.blast_valve_off.measured());
  REQUIRE(d.wire.drive_enable_off.measured());
  CHECK(d.wire.drive_enable_off.ns == base.wire.drive_enable_off.ns + 7 * kMs);
  // The blast valve does not wait for the late request: the driver itself latches the e-stop it read
  // in TPDO1 and forces the RPDO off (defence in depth below the supervisor).
  CHECK(d.wire.blast_valve_off.ns == base.wire.blast_valve_off.ns);
  CHECK(d.wire.zero_force.ns == base.wire.zero_force.ns);  // the force path was not slowed
  CHECK(d.internal_ticks == base.internal_ticks);          // what the controller reports about itself
}

TEST_CASE("Wire reaction, negative control: a stalled safety-I/O stage makes every figure grow, the internal one stays 0", "[sim][wire]") {
  const Outcome base = press_estop("base4", {});
  Variant stalled;
  stalled.stalled_polls_at_press = 7;  // the bus is not read for 7 ticks after the press
  const Outcome d = press_estop("stall7", stalled);
  REQUIRE(d.wire.blast_valve_off.measured());
  REQUIRE(d.wire.zero_force.measured());
  CHECK(d.wire.blast_valve_off.ns == base.wire.blast_valve_off.ns + 7 * kMs);
  CHECK(d.wire.zero_force.ns == base.wire.zero_force.ns + 7 * kMs);
  CHECK(d.internal_ticks == 0);  // the controller gated in the tick it saw the input: blind to the stall
}

TEST_CASE("Wire reaction, negative controls: a slower serial line delays the hold, a longer stop the drive", "[sim][wire]") {
  const Outcome base = press_estop("base3", {});
  Variant slow_line;
  slow_line.baud = 38'400;
  const Outcome l = press_estop("baud38400", slow_line);
  REQUIRE(l.wire.robot_hold.measured());
  REQUIRE(base.wire.robot_hold.measured());
  // The `$H` follows the end of the stop; on the slower line it crosses later behind the stop.
  CHECK(l.wire.robot_hold.ns - l.wire.drive_enable_off.ns > base.wire.robot_hold.ns - base.wire.drive_enable_off.ns);
  Variant never_at_rest;  // the arm never reads "at rest": the stop lasts its whole timeout
  never_at_rest.at_rest_speed = 0.0;
  never_at_rest.stop_timeout_s = 1.2;
  const Outcome s = press_estop("longstop", never_at_rest);
  REQUIRE(s.wire.drive_enable_off.measured());
  CHECK(s.wire.drive_enable_off.ns >= 1200 * kMs);
  CHECK(s.wire.drive_enable_off.ns > base.wire.drive_enable_off.ns);
}
