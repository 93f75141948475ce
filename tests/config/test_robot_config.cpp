// The [robot] section: the shipped default equals the built-in thesis model, and every kind of bad
// input yields a diagnostic naming file, line, key, the value found and what is allowed.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "vf2/config/config.hpp"
#include "vf2/config/robot_config.hpp"
#include "vf2/core/kinematics.hpp"
#include "vf2/testing/read_file.hpp"

using namespace vf2;
using namespace vf2::config;

namespace {
std::string slurp(const std::string& path) { return vf2::testing::read_text_file(path); }
LoadResult load_fixture(const std::string& name) {
  return load_config(slurp(std::string(VF2_FIXTURE_DIR) + "/" + name), name);
}
std::string first_error(const LoadResult& r) {
  REQUIRE_FALSE(r.diagnostics.errors.empty());
  return format(r.diagnostics.errors.front());
}
}  // namespace

TEST_CASE("The shipped vm6083.toml is the thesis model, frame for frame", "[config][robot]") {
  const LoadResult r = load_config(slurp(std::string(VF2_CONFIG_DIR) + "/vm6083.toml"), "vm6083.toml");
  INFO(r.diagnostics.to_string());
  REQUIRE(r.ok());
  const RobotModel a = r.config.robot, b = thesis_vm6083_model();
  REQUIRE(a.frame_count == b.frame_count);
  REQUIRE(a.end_effector_frame == b.end_effector_frame);
  for (std::size_t i = 0; i < 13; ++i) {
    INFO("frame " << i + 1);
    REQUIRE(a.frames[i].theta == Approx(b.frames[i].theta).margin(1e-15));
    REQUIRE(a.frames[i].alpha == Approx(b.frames[i].alpha).margin(1e-15));
    REQUIRE(a.frames[i].a == Approx(b.frames[i].a).margin(1e-15));
    REQUIRE(a.frames[i].b == Approx(b.frames[i].b).margin(1e-15));
    REQUIRE(a.frames[i].slot == b.frames[i].slot);
    REQUIRE(a.frames[i].joint == b.frames[i].joint);
  }
  for (std::size_t j = 0; j < 7; ++j) {
    INFO("joint " << j + 1);
    REQUIRE(a.joints[j].type == b.joints[j].type);
    REQUIRE(a.joints[j].min == Approx(b.joints[j].min));
    REQUIRE(a.joints[j].max == Approx(b.joints[j].max));
    REQUIRE(a.joints[j].max_speed == Approx(b.joints[j].max_speed));
    REQUIRE(a.joints[j].inertia == Approx(b.joints[j].inertia));
    REQUIRE(a.joints[j].damping == Approx(b.joints[j].damping));
  }
  REQUIRE(check_model(a) == Status::Ok);
}

TEST_CASE("An empty document gives the thesis model", "[config][robot]") {
  const LoadResult r = load_config("", "empty.toml");
  REQUIRE(r.ok());
  REQUIRE(r.config.robot.frame_count == 13);
}

TEST_CASE("A base transform in mm/deg is converted to SI", "[config][robot]") {
  std::string text = slurp(std::string(VF2_CONFIG_DIR) + "/vm6083.toml");
  const auto pos = text.find("position_mm = [0.0, 0.0, 0.0]");
  REQUIRE(pos != std::string::npos);
  text.replace(pos, 29, "position_mm = [1500.0, -200.0, 300.0]");
  const auto rpy = text.find("rpy_deg = [0.0, 0.0, 0.0]");
  text.replace(rpy, 25, "rpy_deg = [0.0, 0.0, 90.0]");
  const LoadResult r = load_config(text, "moved.toml");
  INFO(r.diagnostics.to_string());
  REQUIRE(r.ok());
  REQUIRE((r.config.robot.base.p - Vec3(1.5, -0.2, 0.3)).norm() < 1e-12);
  REQUIRE((r.config.robot.base.R * Vec3::UnitX() - Vec3::UnitY()).norm() < 1e-12);
}

TEST_CASE("Config error kinds: one fixture each, with the exact message", "[config][errors]") {
  SECTION("TOML syntax error names file and line") {
    const auto r = load_fixture("syntax_error.toml");
    const std::string e = first_error(r);
    REQUIRE(e.rfind("syntax_error.toml:2: TOML syntax error:", 0) == 0);
  }
  SECTION("wrong type names the key, the value and what is allowed") {
    REQUIRE(first_error(load_fixture("wrong_type.toml")) ==
            "wrong_type.toml:2: key 'robot.end_effector_frame' = \"thirteen\": expected an integer; allowed: [1, 16]");
  }
  SECTION("out of range") {
    REQUIRE(first_error(load_fixture("out_of_range.toml")) ==
            "out_of_range.toml:5: key 'robot.frames[0].joint' = 9: out of range; allowed: [0, 7]");
  }
  SECTION("unknown key (a typo never becomes a silent default)") {
    REQUIRE(first_error(load_fixture("unknown_key.toml")) ==
            "unknown_key.toml:3: key 'robot.end_efector_frame' = 12: unknown key (misspelt, or not valid in this "
            "section); did you mean 'end_effector_frame'?");
  }
  SECTION("a value outside a set of choices") {
    REQUIRE(first_error(load_fixture("bad_choice.toml")) ==
            "bad_choice.toml:5: key 'robot.frames[0].slot' = \"gamma\": not one of the allowed values; allowed: none | theta | alpha | b");
  }
  SECTION("a required key is missing") {
    const auto r = load_fixture("missing_required.toml");
    REQUIRE(first_error(r) == "missing_required.toml:1: key 'robot.end_effector_frame': required integer is missing; allowed: [1, 16]");
  }
  SECTION("an array of the wrong length") {
    REQUIRE(first_error(load_fixture("bad_array.toml")) ==
            "bad_array.toml:2: key 'robot.base.position_mm' = [0.0, 0.0]: expected an array of exactly 3 numbers");
  }
  SECTION("an unknown section") {
    REQUIRE(first_error(load_fixture("unknown_section.toml")) ==
            "unknown_section.toml:1: key 'robto' = (a table): unknown key (misspelt, or not valid in this section); "
            "did you mean 'robot'?");
  }
}

TEST_CASE("A model whose joints and frames disagree is refused", "[config][robot]") {
  std::string text = slurp(std::string(VF2_CONFIG_DIR) + "/vm6083.toml");
  // Make J7 (prismatic) drive a theta slot.
  const auto pos = text.find("joint = 7\nslot = \"b\"");
  REQUIRE(pos != std::string::npos);
  text.replace(pos, 20, "joint = 7\nslot = \"theta\"");
  const LoadResult r = load_config(text, "bad_model.toml");
  REQUIRE_FALSE(r.ok());
  REQUIRE(format(r.diagnostics.errors.front()).find("frame 13 is inconsistent") != std::string::npos);
}

TEST_CASE("A joint limit pair in the wrong order is refused", "[config][robot]") {
  std::string text = slurp(std::string(VF2_CONFIG_DIR) + "/vm6083.toml");
  const auto pos = text.find("min_deg = -170.0\nmax_deg = 170.0");
  REQUIRE(pos != std::string::npos);
  text.replace(pos, 32, "min_deg = 170.0\nmax_deg = -170.0");
  const LoadResult r = load_config(text, "limits.toml");
  REQUIRE_FALSE(r.ok());
  REQUIRE(format(r.diagnostics.errors.front()).find("key 'robot.joints[0].max_deg'") != std::string::npos);
  REQUIRE(format(r.diagnostics.errors.front()).find("upper limit must be above the lower limit") != std::string::npos);
}

TEST_CASE("The schema documents every [robot] key with unit and default", "[config][schema]") {
  const SchemaSink s = config_schema();
  auto find = [&](const std::string& path) -> const KeyDoc* {
    for (const auto& k : s.keys)
      if (k.path == path) return &k;
    return nullptr;
  };
  REQUIRE(find("robot.frames[].theta_deg") != nullptr);
  REQUIRE(find("robot.frames[].theta_deg")->unit == "deg");
  REQUIRE(find("robot.joints[].min_mm") != nullptr);
  REQUIRE(find("robot.joints[].max_speed_deg_s") != nullptr);
  REQUIRE(find("robot.base.position_mm")->default_value == "[0, 0, 0]");
  const std::string md = schema_markdown(s);
  REQUIRE(md.find("| `robot.joints[].inertia` | number | kg·m² (kg for prismatic) | required |") != std::string::npos);
}
