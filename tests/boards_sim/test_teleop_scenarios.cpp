// The teleop-mode scenarios (#17) pass, and their negative controls fail them: the same grip motion
// with the mode's button never held, and (orientation-mode) the default attraction slope K_s = 200 /m
// whose dead zone lets the locked spot drift.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "vf2/hil/teleop_scenarios.hpp"

namespace {
using namespace vf2::hil;  // ScenarioOptions, ScenarioSummary (hil/, since the one-library move)

ScenarioOptions options(const std::string& name) {
  ScenarioOptions opt;
  opt.quick = true;
  opt.live_status = false;
  opt.out_dir = (std::filesystem::temp_directory_path() / ("vf2_teleop_" + name)).string();
  return opt;
}
double figure(const ScenarioSummary& s, const std::string& key) {
  for (const auto& [k, v] : s.figures)
    if (k == key) return v;
  FAIL("no figure " << key);
  return 0.0;
}
bool has_failure(const ScenarioSummary& s, const std::string& start) {
  for (const auto& f : s.failures)
    if (f.rfind(start, 0) == 0) return true;
  return false;
}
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

  TeleopModeVariant soft;
  soft.k_s = 200.0;
  const ScenarioSummary b = run_orientation_mode_variant(options("orientation_ks200"), soft);
  CHECK_FALSE(b.passed);
  CHECK(has_failure(b, "the spot drifted"));
}

TEST_CASE("stream-length passes: 200 -> 400 mm by the operator, spot held, then held, without button 3 it fails",
          "[sim][teleop][scenario]") {
  const ScenarioSummary s = run_stream_length_variant(options("stream"), {});
  for (const auto& f : s.failures) UNSCOPED_INFO(f);
  CHECK(s.passed);
  CHECK(figure(s, "stream_length_set_mm") == Approx(400.0).margin(10.0));
  CHECK(figure(s, "stream_length_end_mm") == figure(s, "stream_length_set_mm"));

  TeleopModeVariant no_button;
  no_button.press_button = false;
  const ScenarioSummary n = run_stream_length_variant(options("stream_nobutton"), no_button);
  CHECK_FALSE(n.passed);
  CHECK(has_failure(n, "the operator set the stream length to 200.0 mm"));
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
