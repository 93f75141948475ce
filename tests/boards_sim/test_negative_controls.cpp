// Every HIL scenario's pass criterion can fail (issue 16): each scenario's negative control — a deliberately
// wrong input listed in scenarios() (ScenarioInfo::negative_controls) — is run in its quick variant and must
// FAIL with the failure its control names. fig-4-15-kf carries its controls inside its own run (K_f below
// (4.36) must break through, the thesis Er must be flagged as oscillating: its criteria fail otherwise);
// the teleop-mode scenarios' controls are in test_teleop_scenarios.cpp (issue 17).
#include <catch2/catch.hpp>

#include <set>
#include <stdexcept>
#include <string>

#include "vf2/testing/scratch_path.hpp"
#include "vf2/hil/scenario.hpp"

namespace {

using vf2::hil::NegativeControl;
using vf2::hil::ScenarioInfo;
using vf2::hil::ScenarioOptions;
using vf2::hil::ScenarioSummary;

ScenarioOptions quick_options(const std::string& dir) {
  ScenarioOptions opt;
  opt.quick = true;
  opt.live_status = false;
  opt.out_dir = vf2::testing::scratch_path(dir);
  return opt;
}

// Runs `scenario` (quick) under its negative control `control`: it must fail, naming the criterion.
void require_control_fails(const std::string& scenario, const std::string& control) {
  const ScenarioInfo* info = vf2::hil::find_scenario(scenario);
  REQUIRE(info != nullptr);
  const NegativeControl* nc = nullptr;
  for (const NegativeControl& c : info->negative_controls)
    if (c.name == control) nc = &c;
  REQUIRE(nc != nullptr);
  ScenarioOptions opt = quick_options(scenario + "-" + control);
  opt.negative_control = control;
  const ScenarioSummary s = info->run(opt);
  std::string all;
  for (const std::string& f : s.failures) all += f + "\n";
  INFO(scenario << " under " << control << " (" << nc->wrong_input << "): failures\n" << all);
  CHECK(s.negative_control == control);
  REQUIRE_FALSE(s.passed);
  CHECK(all.find(nc->must_fail) != std::string::npos);
}

}  // namespace

TEST_CASE("Negative controls: every scenario of the safety area lists one, and an unknown one is refused by name",
          "[sim][negative]") {
  for (const char* name : {"ibeam-blast", "table-4-1", "field-channel", "fig-3-24-hole", "fig-3-27-speed",
                           "fig-3-28-orientation", "table-5-8-hfsc", "fig-4-12-mapping"}) {
    const ScenarioInfo* info = vf2::hil::find_scenario(name);
    REQUIRE(info != nullptr);
    INFO(name);
    CHECK(!info->negative_controls.empty());
    std::set<std::string> names;
    for (const NegativeControl& c : info->negative_controls) {
      CHECK(!c.must_fail.empty());
      CHECK(names.insert(c.name).second);
    }
  }
  const ScenarioInfo* info = vf2::hil::find_scenario("fig-3-27-speed");
  REQUIRE(info != nullptr);
  ScenarioOptions opt = quick_options("unknown-control");
  opt.negative_control = "no-such-control";
  try {
    (void)info->run(opt);
    FAIL("an unknown negative control ran");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find("fig-3-27-speed") != std::string::npos);
    CHECK(what.find("no-such-control") != std::string::npos);
    CHECK(what.find("speed-lowered") != std::string::npos);
  }
}

TEST_CASE("Negative control ibeam-blast: a category-1 stop longer than specified fails the drive-enable wire bound",
          "[sim][negative]") {
  require_control_fails("ibeam-blast", "stop-too-long");
}

TEST_CASE("Negative control table-4-1: a slower robot controller than the link expects fails the 10 % cycle band",
          "[sim][negative]") {
  require_control_fails("table-4-1", "slow-robot-controller");
}

TEST_CASE("Negative control fig-3-24-hole: targets behind the solid plate fail the stream-through-the-hole criterion", "[sim][negative]") {
  require_control_fails("fig-3-24-hole", "targets-behind-plate");
}

TEST_CASE("Negative control fig-3-27-speed: speeds that fall instead of rising fail the growing-error criterion", "[sim][negative]") {
  require_control_fails("fig-3-27-speed", "speed-lowered");
}

TEST_CASE("Negative control table-5-8-hfsc: an operator whose scatter does not fall with speed claims no improvement",
          "[sim][negative][hfsc]") {
  require_control_fails("table-5-8-hfsc", "flat-scatter");
}

TEST_CASE("Negative control fig-4-12-mapping: a contraction slower than k_sn fails the (4.27) rate criterion",
          "[sim][negative]") {
  require_control_fails("fig-4-12-mapping", "k_sn-too-small");
}

TEST_CASE("Negative control fig-3-28-orientation: speeds that fall instead of rising fail the growing-error criterion",
          "[sim][negative]") {
  require_control_fails("fig-3-28-orientation", "speed-lowered");
}

TEST_CASE("Negative control field-channel: without the environment's field the operator's raster drives the arm into the steel",
          "[sim][negative]") {
  require_control_fails("field-channel", "no-environment-field");
}
