// Plausibility warnings for the classic unit mistakes (#15 point 10) and the shared message helpers (#22):
// the user's value echoed as written (shortest round-trip), the nearest valid key for a misspelt one. Each
// warning's exact text, and a negative control (the unmodified file) that has none.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "vf2/config/config.hpp"
#include "vf2/config/validate.hpp"
#include "vf2/testing/read_file.hpp"

using namespace vf2;
using namespace vf2::config;

namespace {
std::string slurp(const std::string& path) { return vf2::testing::read_text_file(path); }
std::string config_file(const std::string& name) { return slurp(std::string(VF2_CONFIG_DIR) + "/" + name); }
// Replaces the value after `key = ` at the first occurrence of `key` after `anchor`; returns its line.
std::int64_t set_value(std::string& text, const std::string& anchor, const std::string& key, const std::string& value) {
  const auto a = text.find(anchor);
  REQUIRE(a != std::string::npos);
  const auto k = text.find(key + " = ", a);
  REQUIRE(k != std::string::npos);
  const auto v = k + key.size() + 3;
  const auto end = text.find_first_of(" #\n", v);
  text.replace(v, end - v, value);
  return 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(k), '\n');
}
std::vector<std::string> warnings_for(const Diagnostics& d, const std::string& key) {
  std::vector<std::string> out;
  for (const auto& w : d.warnings)
    if (w.key == key) out.push_back(format(w));
  return out;
}
}  // namespace

TEST_CASE("Numbers are echoed as their shortest round-trip decimal", "[messages][echo]") {
  CHECK(echo_number(0.3) == "0.3");
  CHECK(echo_number(0.1f) == "0.1");
  CHECK(echo_number(static_cast<double>(0.1f)) == "0.10000000149011612");  // why floats have their own overload
  CHECK(echo_number(120.0) == "120");
  CHECK(echo_number(1e-7) == "1e-07");
  CHECK(echo_number(-2.96) == "-2.96");
}

TEST_CASE("A value out of range is echoed as written (0.3, not 0.29999999999999999)", "[messages][echo]") {
  const LoadResult r = load_config("[haptic]\nstream_length_mm = 0.3\n", "s.toml");
  REQUIRE(r.diagnostics.errors.size() == 1);
  CHECK(format(r.diagnostics.errors[0]) == "s.toml:2: key 'haptic.stream_length_mm' = 0.3: out of range; allowed: [100, 500] mm");
  // A float written as a whole number keeps its point (TOML's spelling of a float), arrays element by element.
  const LoadResult a = load_config("[map]\nbounds_min_mm = [1500000.5, 0.25, -3.0]\n", "a.toml");
  REQUIRE(a.diagnostics.errors.size() == 1);
  CHECK(format(a.diagnostics.errors[0]) ==
        "a.toml:2: key 'map.bounds_min_mm' = 1500000.5: element 0 out of range; allowed: [-1000000, 1000000]");
}

TEST_CASE("The nearest valid key is named for a misspelt one", "[messages][nearest]") {
  CHECK(nearest_key("k_fn", {"k_att1_n", "k_f_n", "k_s_per_m"}) == "k_f_n");
  CHECK(nearest_key("K_F_N", {"k_f_n"}) == "k_f_n");            // case-insensitive
  CHECK(nearest_key("robto", {"robot", "map"}) == "robot");      // a swap of neighbours is one typo
  CHECK(nearest_key("completely_else", {"k_f_n"}).empty());     // too far: no guess
  CHECK(did_you_mean("vf3", {"robot", "vf2", "map"}) == "; did you mean 'vf2'?");
  const LoadResult r = load_config("[vf2]\nk_fn = 30\n", "k.toml");
  REQUIRE(r.diagnostics.errors.size() == 1);
  CHECK(format(r.diagnostics.errors[0]) ==
        "k.toml:2: key 'vf2.k_fn' = 30: unknown key (misspelt, or not valid in this section); did you mean 'k_f_n'?");
  const LoadResult c = load_config("[board]\nname = \"bridgepc\"\n", "c.toml");
  REQUIRE(c.diagnostics.errors.size() == 1);
  CHECK(format(c.diagnostics.errors[0]) ==
        "c.toml:2: key 'board.name' = \"bridgepc\": not one of the allowed values; allowed: sim | bridge_pc; did you "
        "mean 'bridge_pc'?");
  const LoadResult s = load_config("[vf3]\nk_f_n = 30\n", "v.toml");
  REQUIRE(s.diagnostics.errors.size() == 1);
  CHECK(format(s.diagnostics.errors[0]) ==
        "v.toml:1: key 'vf3' = (a table): unknown key (misspelt, or not valid in this section); did you mean 'vf2'?");
}

TEST_CASE("Plausibility: metres typed into a mm key (capsule radius_mm = 0.12) is a warning naming the fix",
          "[messages][plausibility]") {
  std::string text = config_file("sim.toml");
  const LoadResult clean = load_config(text, "sim.toml");
  REQUIRE(clean.ok());
  CHECK(warnings_for(clean.diagnostics, "capsules.link[0].radius_mm").empty());  // negative control
  const auto line = set_value(text, "[[capsules.link]]", "radius_mm", "0.12");
  const LoadResult r = load_config(text, "m.toml");
  INFO(r.diagnostics.to_string());
  CHECK(r.ok());  // a warning, not an error
  const auto w = warnings_for(r.diagnostics, "capsules.link[0].radius_mm");
  REQUIRE(w.size() == 1);
  CHECK(w[0] == "m.toml:" + std::to_string(line) +
                    ": key 'capsules.link[0].radius_mm' = 0.12: implausible for a capsule radius around a link in mm "
                    "(plausible: 5 to 1000 mm), plausible in metres; if metres were meant, write radius_mm = 120");
  // 0.12 of a field depth likewise; an honest small value that is not metres either (0.0001) says nothing.
  const LoadResult er = load_config("[vf2]\ner_min_mm = 0.05\n", "e.toml");
  CHECK(warnings_for(er.diagnostics, "vf2.er_min_mm") ==
        std::vector<std::string>{"e.toml:2: key 'vf2.er_min_mm' = 0.05: implausible for a field depth in mm (plausible: "
                                 "1 to 5000 mm), plausible in metres; if metres were meant, write er_min_mm = 50"});
  CHECK(warnings_for(load_config("[vf2]\ner_min_mm = 0.0001\n", "e.toml").diagnostics, "vf2.er_min_mm").empty());
}

TEST_CASE("Plausibility: radians typed into degree keys (J1 limits ±2.96) is a warning naming the fix",
          "[messages][plausibility]") {
  std::string text = config_file("vm6083.toml");
  const LoadResult clean = load_config(text, "vm6083.toml");
  REQUIRE(clean.ok());
  CHECK(warnings_for(clean.diagnostics, "robot.joints[0].max_deg").empty());  // negative control
  const auto pos = text.find("min_deg = ");
  REQUIRE(pos != std::string::npos);
  set_value(text, "[[robot.joints]]", "min_deg", "-2.96");
  const auto line = set_value(text, "[[robot.joints]]", "max_deg", "2.96");
  const LoadResult r = load_config(text, "rad.toml");
  INFO(r.diagnostics.to_string());
  CHECK(r.ok());
  const auto w = warnings_for(r.diagnostics, "robot.joints[0].max_deg");
  REQUIRE(w.size() == 1);
  // 2.96 rad = 169.5954° -> 169.6 to the 0.1°.
  CHECK(w[0] == "rad.toml:" + std::to_string(line) +
                    ": key 'robot.joints[0].max_deg' = 2.96: the range of J1, -2.96 .. 2.96 deg, is only 5.92° wide: "
                    "plausible in radians, not in degrees; if radians were meant, write min_deg = -169.6, max_deg = 169.6");
}

TEST_CASE("arm_reach_m: Σ(|a|+|b|) plus the prismatic stroke, hand-worked", "[messages][plausibility]") {
  RobotModel m;
  m.frame_count = 3;
  m.end_effector_frame = 3;
  m.frames[0].a = 0.5;
  m.frames[1].b = -0.25;
  m.frames[2].slot = JointSlot::B;
  m.frames[2].joint = 0;
  m.joints[0].type = JointType::Prismatic;
  m.joints[0].min = -0.1;
  m.joints[0].max = 0.3;
  CHECK(arm_reach_m(m) == Approx(0.5 + 0.25 + 0.3).epsilon(1e-12));
}

TEST_CASE("Plausibility: a map far beyond the arm's reach asks for --scale 0.001", "[messages][plausibility]") {
  const LoadResult r = load_config("", "far.toml");
  REQUIRE(r.ok());
  MapSummary m;
  m.source = "scan.vf2map";
  m.point_count = 10;
  m.bounds_min = Vec3(0.0, -600.0, 0.0);  // a 1.3 m-wide structure read in mm as metres: 1,300 m
  m.bounds_max = Vec3(500.0, 700.0, 400.0);
  const double reach = arm_reach_m(r.config.robot);  // computed, so a model change keeps the test true
  REQUIRE(reach > 0.5);
  REQUIRE(reach < 5.0);
  const double far = std::sqrt(500.0 * 500.0 + 700.0 * 700.0 + 400.0 * 400.0);
  Diagnostics d;
  validate_against_map(r.config, nullptr, "far.toml", d, m);  // also errors: the map is outside the grid
  REQUIRE(d.warnings.size() == 1);
  CHECK(format(d.warnings[0]) ==
        "far.toml: key 'map': the map scan.vf2map reaches " + echo_number(std::round(far)) + " m from the robot base, " +
            echo_number(std::round(far / reach)) + " times the arm's reach (" +
            echo_number(std::round(reach * 100.0) / 100.0) +
            " m): imported in mm without --scale 0.001? (re-import it: vf2map import SCAN --scale 0.001 ...)");
  // Negative control: the same structure in metres.
  m.bounds_min /= 1000.0;
  m.bounds_max /= 1000.0;
  Diagnostics ok;
  validate_against_map(r.config, nullptr, "far.toml", ok, m);
  CHECK(ok.warnings.empty());
}
