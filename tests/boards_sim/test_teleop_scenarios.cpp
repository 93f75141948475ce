// The teleop-mode scenarios (#17) pass with the shipped configuration, and their negative controls fail
// them: the same grip motion with the mode's button never held; (orientation-mode) the held spot at the
// position slope k_s_per_m = 200 /m, whose dead zone lets it drift; (stream-length) J7 free in position mode.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "vf2/config/config.hpp"
#include "vf2/hil/sim_world.hpp"
#include "vf2/hil/teleop_scenarios.hpp"
#include "vf2/runtime/control_app.hpp"

#include "scenario_checks.hpp"

namespace {
using namespace vf2::hil;  // ScenarioOptions, ScenarioSummary (hil/, since the one-library move)

ScenarioOptions options(const std::string& name) { return testing::quick_options("vf2_teleop_" + name); }
using testing::figure;
bool has_failure(const ScenarioSummary& s, const std::string& text) { return testing::has_failure_starting(s, text); }
}  // namespace

TEST_CASE("orientation-mode passes: the nozzle turns >= 30 deg about the locked spot, no jump", "[sim][teleop][scenario]") {
  const ScenarioSummary s = run_orientation_mode_variant(options("orientation"), {});
  for (const auto& f : s.failures) UNSCOPED_INFO(f);
  CHECK(s.passed);
  CHECK(figure(s, "nozzle_turn_deg") >= 30.0);
  CHECK(figure(s, "spot_drift_max_mm") <= 5.0);
  CHECK(figure(s, "jump_max_mm") <= 5.0);
  CHECK(s.final_state == "Teleop");
}

TEST_CASE("orientation-mode negative controls: no button, or the default K_s, fail it", "[sim][teleop][scenario]") {
  TeleopModeVariant no_button;
  no_button.press_button = false;
  const ScenarioSummary a = run_orientation_mode_variant(options("orientation_nobutton"), no_button);
  CHECK_FALSE(a.passed);
  CHECK(has_failure(a, "the nozzle direction turned"));
  CHECK(has_failure(a, "the spot drifted"));
  CHECK(has_failure(a, "press and release not both seen"));
  CHECK(std::isnan(figure(a, "jump_max_mm")));  // no switch: not measured, never 0

  // The held spot at the position slope k_s_per_m (200 /m): (3.28)'s dead zone lets the spot slide.
  TeleopModeVariant soft;
  soft.k_s_held = vf2::hil::default_app_params().controller.vf2.attractive.k_s;
  REQUIRE(soft.k_s_held == 200.0);
  const ScenarioSummary b = run_orientation_mode_variant(options("orientation_ks200"), soft);
  CHECK_FALSE(b.passed);
  CHECK(has_failure(b, "the spot drifted"));
}

TEST_CASE("The teleop scenarios run the shipped attraction: config/sim.toml and bridge_pc.toml equal default_app_params",
          "[sim][teleop][scenario][config]") {
  const vf2::field::AttractiveParams want = vf2::hil::default_app_params().controller.vf2.attractive;
  CHECK(want.k_s_held == 2000.0);
  CHECK(want.axis_point_weight == 0.5);
  for (const char* name : {"sim.toml", "bridge_pc.toml"}) {
    std::ifstream in(std::string(VF2_SOURCE_DIR) + "/config/" + name);
    std::stringstream text;
    text << in.rdbuf();
    const vf2::config::LoadResult r = vf2::config::load_config(text.str(), name);
    INFO(name << "\n" << r.diagnostics.to_string());
    REQUIRE(r.ok());
    const vf2::runtime::AppParams p = vf2::runtime::app_params_from(r);
    const vf2::field::AttractiveParams& a = p.controller.vf2.attractive;
    CHECK(a.k_att1 == want.k_att1);
    CHECK(a.k_s == want.k_s);
    CHECK(a.k_s_held == want.k_s_held);
    CHECK(a.epsilon0 == want.epsilon0);
    CHECK(a.axis_point_weight == want.axis_point_weight);
    CHECK(p.hold_stream_length == vf2::hil::default_app_params().hold_stream_length);
  }
}

TEST_CASE("stream-length passes: 200 -> 400 mm by the operator, spot held, then held, without button 3 it fails",
          "[sim][teleop][scenario]") {
  const ScenarioSummary s = run_stream_length_variant(options("stream"), {});
  for (const auto& f : s.failures) UNSCOPED_INFO(f);
  CHECK(s.passed);
  CHECK(figure(s, "stream_length_set_mm") == Approx(400.0).margin(10.0));
  CHECK(figure(s, "stream_length_end_mm") == figure(s, "stream_length_set_mm"));

  CHECK(figure(s, "j7_end_mm") == Approx(figure(s, "stream_length_set_mm")).margin(10.0));

  TeleopModeVariant no_button;
  no_button.press_button = false;
  const ScenarioSummary n = run_stream_length_variant(options("stream_nobutton"), no_button);
  CHECK_FALSE(n.passed);
  CHECK(has_failure(n, "the operator set the stream length to 200.0 mm"));

  // The thesis's (3.30) in position mode: J7 moves with the spot and the set length is lost.
  TeleopModeVariant free_j7;
  free_j7.hold_stream_length = false;
  const ScenarioSummary f = run_stream_length_variant(options("stream_free_j7"), free_j7);
  CHECK_FALSE(f.passed);
  CHECK(has_failure(f, "J7 was not held in position mode"));
}

TEST_CASE("six-dof passes through StylusDevice and MockStylus: the nozzle follows the stylus, with the pose dropped it fails",
          "[sim][teleop][scenario][six-dof]") {
  const ScenarioSummary s = run_six_dof_variant(options("six_dof"), {});
  for (const auto& f : s.failures) UNSCOPED_INFO(f);
  CHECK(s.passed);
  CHECK(figure(s, "nozzle_turn_deg") >= 30.0);
  CHECK(s.final_state == "Teleop");

  TeleopModeVariant dropped;
  dropped.use_pose = false;
  const ScenarioSummary n = run_six_dof_variant(options("six_dof_dropped"), dropped);
  CHECK_FALSE(n.passed);
  CHECK(has_failure(n, "the nozzle turned"));
}

TEST_CASE("six-dof: why the spot lags during the tilt - the two axis points out-pull the spot, not a target or l_s error",
          "[sim][teleop][scenario][six-dof][lag]") {
  // The stylus tip stays put while it turns 35 deg about it. Measured on the mock robot: the spot's own target
  // (the tip through the workspace mapping) moves little, the axis point of (4.17) is where the controller's
  // (3.33) puts it, and the lag is the force balance of (4.19): two points on the nozzle pull the arm round with
  // up to 2 K_att against the spot's K_att. With their weight halved (the shipped vf2.axis_point_weight) the spot
  // lags much less: 69.7 -> 7.7 mm measured.
  TeleopModeVariant thesis;
  thesis.axis_point_weight = 1.0;  // the thesis's equal pulls
  const ScenarioSummary full = run_six_dof_variant(options("six_dof_w1"), thesis);
  CHECK_FALSE(full.passed);  // the lag criterion fails at the thesis's weights
  CHECK(has_failure(full, "the spot lagged"));
  const ScenarioSummary weak = run_six_dof_variant(options("six_dof_w05"), {});  // shipped: 0.5
  CHECK(weak.passed);
  const double lag_full = figure(full, "spot_drift_max_mm"), lag_half = figure(weak, "spot_drift_max_mm");
  UNSCOPED_INFO("spot lag during the tilt: " << lag_full << " mm at weight 1, " << lag_half << " mm at 0.5; spot target moved "
                << figure(full, "spot_target_drift_max_mm") << " mm; nozzle turn " << figure(full, "nozzle_turn_deg")
                << " / " << figure(weak, "nozzle_turn_deg") << " deg; final " << figure(full, "spot_final_drift_mm") << " / "
                << figure(weak, "spot_final_drift_mm") << " mm");
  CHECK(figure(full, "axis_target_mismatch_max_mm") <= 0.1);  // (4.17)'s l_s = (3.33)'s: no mismatch
  CHECK(figure(full, "axis_link_mismatch_max_mm") <= 0.1);    // and the robot's bend is 97 mm + q7 behind the spot
  CHECK(figure(full, "spot_target_drift_max_mm") < 0.2 * lag_full);  // the target did not run away with the spot
  CHECK(lag_half < 0.8 * lag_full);                                   // the pull balance sets the lag
}
