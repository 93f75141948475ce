// restricted-panel (issue 20) passes, and its negative controls fail it: without the stream field the
// interlock alone still keeps the valve shut near the panel (while the spot reaches the panel), and with
// the interlock disabled too the wire-side criterion catches the valve open at the panel.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "vf2/hil/restricted_panel.hpp"

namespace {
using namespace vf2::hil;

ScenarioOptions options(const std::string& name) {
  ScenarioOptions opt;
  opt.quick = true;
  opt.live_status = false;
  opt.out_dir = (std::filesystem::temp_directory_path() / ("vf2_restricted_" + name)).string();
  return opt;
}
double figure(const ScenarioSummary& s, const std::string& key) {
  for (const auto& [k, v] : s.figures)
    if (k == key) return v;
  FAIL("no figure " << key);
  return 0.0;
}
bool has_failure(const ScenarioSummary& s, const std::string& part) {
  for (const auto& f : s.failures)
    if (f.find(part) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_CASE("restricted-panel passes: 0 ticks with the valve open near the panel, the spot never on it", "[sim][restricted][scenario]") {
  const ScenarioSummary s = run_restricted_panel_variant(options("all"), {});
  for (const auto& f : s.failures) UNSCOPED_INFO(f);
  CHECK(s.passed);
  CHECK(figure(s, "restricted_points") > 100);
  CHECK(figure(s, "valve_open_near_restricted_ticks") == 0);
  CHECK(figure(s, "valve_open_ticks_phase1") > 1000);   // the work beside the panel was done
  CHECK(figure(s, "valve_interlock_trips_phase2") >= 1);  // the adversary was stopped by the valve
  CHECK(figure(s, "min_spot_restricted_mm") >= 20.0);
}

TEST_CASE("restricted-panel negative controls: without the field the interlock alone holds, without both it fails",
          "[sim][restricted][scenario]") {
  RestrictedPanelVariant no_field;
  no_field.stream_field = false;
  const ScenarioSummary a = run_restricted_panel_variant(options("no_field"), no_field);
  for (const auto& f : a.failures) UNSCOPED_INFO(f);
  CHECK(figure(a, "valve_open_near_restricted_ticks") == 0);  // the interlock alone: never open near the panel
  CHECK(has_failure(a, "the spot came within"));              // but nothing keeps the spot off the panel

  RestrictedPanelVariant none = no_field;
  none.interlock = false;
  const ScenarioSummary b = run_restricted_panel_variant(options("none"), none);
  CHECK_FALSE(b.passed);
  CHECK(figure(b, "valve_open_near_restricted_ticks") > 0);
  CHECK(has_failure(b, "ticks with the blast valve open on the wire and the stream within"));
}
