// restricted-panel (issue 20) passes, and its negative controls fail it: without the stream field the
// interlock alone still keeps the valve shut near the panel (while the spot reaches the panel), and with
// the interlock disabled too the wire-side criterion catches the valve open at the panel.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "vf2/hil/restricted_panel.hpp"

#include "scenario_checks.hpp"

namespace {
using namespace vf2::hil;

ScenarioOptions options(const std::string& name) { return testing::quick_options("vf2_restricted_" + name); }
using testing::figure;
bool has_failure(const ScenarioSummary& s, const std::string& text) { return testing::has_failure_containing(s, text); }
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

// With the stream field off, the interlock alone must keep the valve shut near the panel. It failed after #17's
// J7 hold (session 6: 161 ticks with the valve open and the real stream 11.7 mm from the panel) while the
// interlock judged only the commanded (virtual robot's) stream, which the arm lags by tens of millimetres at
// speed; it now also judges a lower bound for the real arm on its way from its reported pose
// (Controller::measured_stream_restricted_distance) — judging the reported pose alone still left 27 ticks
// open at 28.6 mm (the reports come one robot cycle apart).
TEST_CASE("restricted-panel: without the stream field the interlock alone never leaves the valve open near the panel",
          "[sim][restricted][scenario]") {
  RestrictedPanelVariant no_field;
  no_field.stream_field = false;
  const ScenarioSummary a = run_restricted_panel_variant(options("no_field"), no_field);
  for (const auto& f : a.failures) UNSCOPED_INFO(f);
  CHECK(figure(a, "valve_open_near_restricted_ticks") == 0);  // the interlock alone: never open near the panel
}

TEST_CASE("restricted-panel negative control: without the field and the interlock the wire-side criterion fails",
          "[sim][restricted][scenario]") {
  RestrictedPanelVariant none;
  none.stream_field = false;
  none.interlock = false;
  const ScenarioSummary b = run_restricted_panel_variant(options("none"), none);
  CHECK_FALSE(b.passed);
  CHECK(figure(b, "valve_open_near_restricted_ticks") > 0);
  CHECK(has_failure(b, "ticks with the blast valve open on the wire and the stream within"));
}
