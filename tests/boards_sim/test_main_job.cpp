// The main job (vf2d --board sim --scenario ibeam-blast --quick) passes its criteria and is
// bit-reproducible: the same telemetry hash twice.
#include <catch2/catch.hpp>

#include <filesystem>

#include "vf2/testing/scratch_path.hpp"
#include "vf2/hil/scenario.hpp"

TEST_CASE("Main job: ibeam-blast (quick) passes and is bit-reproducible", "[sim][main-job]") {
  const vf2::hil::ScenarioInfo* info = vf2::hil::find_scenario("ibeam-blast");
  REQUIRE(info != nullptr);
  vf2::hil::ScenarioOptions opt;
  opt.quick = true;
  opt.live_status = false;
  opt.out_dir = vf2::testing::scratch_path("vf2_main_job_a");
  const auto a = info->run(opt);
  opt.out_dir = vf2::testing::scratch_path("vf2_main_job_b");
  const auto b = info->run(opt);
  for (const auto& f : a.failures) UNSCOPED_INFO(f);
  REQUIRE(a.passed);
  REQUIRE(a.intrusions == 0);
  REQUIRE(a.estop_reaction_ticks <= 1);
  REQUIRE(a.telemetry_dropped == 0);
  REQUIRE(a.telemetry_records == a.ticks);
  REQUIRE(a.telemetry_hash == b.telemetry_hash);
  REQUIRE(a.ticks == b.ticks);
}

// The e-stop figure measured on the wires, in the mocks' clock: from the press frame the safety node put
// on the CAN bus to each gated output off on its own wire. It cannot be 0 (the node reads the bus once a
// tick, the RPDO answering the press crosses it after the press), and the stop's outputs (drive enable,
// `$H`) come only after the category-1 deceleration.
TEST_CASE("Main job: the e-stop reaction is measured on the wires, from the press frame", "[sim][main-job][wire]") {
  const vf2::hil::ScenarioInfo* info = vf2::hil::find_scenario("ibeam-blast");
  REQUIRE(info != nullptr);
  vf2::hil::ScenarioOptions opt;
  opt.quick = true;
  opt.live_status = false;
  opt.out_dir = vf2::testing::scratch_path("vf2_main_job_wire");
  const auto s = info->run(opt);
  INFO(vf2::hil::format_summary(s));
  const vf2::hil::WireReaction& w = s.estop_wire;
  REQUIRE(w.reference > 0);
  REQUIRE(w.blast_valve_off.measured());
  REQUIRE(w.drive_enable_off.measured());
  REQUIRE(w.robot_hold.measured());
  REQUIRE(w.zero_force.measured());
  // One node read after the press: the RPDO sent in the tick that saw the TPDO arrives at the next.
  CHECK(w.blast_valve_off.ns == 1'000'000);
  CHECK(w.zero_force.ns == 1'000'000);
  // Drive enable and the hold only once the stop has brought the arm to rest (or timed out).
  CHECK(w.drive_enable_off.ns > w.blast_valve_off.ns);
  CHECK(w.drive_enable_off.ns <= 1'002'000'000);
  CHECK(w.robot_hold.ns >= w.drive_enable_off.ns - 2'000'000);
  REQUIRE(s.passed);
}
