// The field configuration readers: absent sections give the thesis defaults, every key is read in its
// edge unit and converted to SI, and each kind of bad value yields a diagnostic naming key, line and value.
#include <catch2/catch.hpp>

#include <string>

#include "vf2/config/field_config.hpp"

using namespace vf2;
using namespace vf2::config;

namespace {
struct Doc {
  Diagnostics diag;
  toml::table table;
  explicit Doc(const std::string& text) {
    auto t = parse_toml(text, "test.toml", diag);
    REQUIRE(t.has_value());
    table = *t;
  }
  Section section(const char* name) {
    return Section(table.get_as<toml::table>(name), name, "test.toml", &diag);
  }
  std::string errors() const { return diag.to_string(); }
};
}  // namespace

TEST_CASE("field config: absent sections give the thesis defaults") {
  Doc d("");
  auto s1 = d.section("capsules");
  const auto caps = read_capsules(s1, thesis_vm6083_model());
  auto s2 = d.section("platform");
  const auto pf = read_platform(s2);
  auto s3 = d.section("vf2");
  const auto v = read_vf2(s3);
  auto s4 = d.section("map");
  const auto m = read_map(s4);
  INFO(d.errors());
  REQUIRE(d.diag.ok());
  const auto thesis = field::thesis_capsules();
  REQUIRE(caps.count == thesis.count);
  CHECK(caps.pair_count == thesis.pair_count);
  for (int i = 0; i < caps.count; ++i) CHECK(caps.capsules[static_cast<std::size_t>(i)].radius == thesis.capsules[static_cast<std::size_t>(i)].radius);
  CHECK((pf.box.center - field::thesis_platform().box.center).norm() < 1e-12);
  CHECK((pf.box.half - field::thesis_platform().box.half).norm() < 1e-12);
  CHECK(v.params.k_f == field::Vf2Params{}.k_f);
  CHECK(v.params.er.er_min == Approx(field::Vf2Params{}.er.er_min));
  CHECK(v.nearest == NearestMethod::Ours);
  CHECK(m.voxel_size == Approx(0.1));
  CHECK(m.max_points == field::MapConfig{}.max_points);
}

TEST_CASE("field config: a full document is read in edge units and converted to SI") {
  Doc d(R"(
[capsules]
[[capsules.link]]
name = "arm"
frame_a = 4
frame_b = 5
link = 5
radius_mm = 80
[[capsules.link]]
name = "fore"
frame_a = 7
offset_a_mm = [0, 0, 10]
frame_b = 9
link = 8
radius_mm = 70
shape = "eb"
k_p = 1.35
platform = false
[[capsules.link]]
name = "tip"
frame_a = 12
frame_b = 12
offset_b_mm = [0, 0, 97]
link = 12
radius_mm = 30
[[capsules.pair]]
a = "arm"
b = "tip"

[platform]
min_mm = [-600, -500, -500]
max_mm = [600, 500, 0]
radius_mm = 25

[vf2]
k_att1_n = 8
k_f_n = 40
er_mode = "joint_velocity"
er_min_mm = 30
er_max_mm = 200
ve_max_mm_s = 300
nearest = "thesis"

[map]
bounds_min_mm = [-2000, -2000, -1000]
bounds_max_mm = [2000, 2000, 2000]
voxel_mm = 50
max_points = 500000
max_voxels = 2000000
)");
  auto s1 = d.section("capsules");
  const auto caps = read_capsules(s1, thesis_vm6083_model());
  auto s2 = d.section("platform");
  const auto pf = read_platform(s2);
  auto s3 = d.section("vf2");
  const auto v = read_vf2(s3);
  auto s4 = d.section("map");
  const auto m = read_map(s4);
  INFO(d.errors());
  REQUIRE(d.diag.ok());
  REQUIRE(caps.count == 3);
  CHECK(caps.capsules[0].radius == Approx(0.08));
  CHECK(caps.capsules[1].shape == field::FieldShape::Ellipsoid);
  CHECK(caps.capsules[1].k_p == 1.35);  // covers the 70 mm forearm: 1.35·435 ≥ 435 + 140 mm
  CHECK(caps.capsules[1].local_a.z() == Approx(0.01));
  CHECK_FALSE(caps.capsules[1].platform);
  CHECK(caps.capsules[2].local_b.z() == Approx(0.097));
  REQUIRE(caps.pair_count == 1);
  CHECK(caps.pairs[0].a == 0);
  CHECK(caps.pairs[0].b == 2);
  CHECK(pf.box.center.z() == Approx(-0.25));
  CHECK(pf.box.half.x() == Approx(0.6));
  CHECK(pf.radius == Approx(0.025));
  CHECK(v.params.attractive.k_att1 == 8.0);
  CHECK(v.params.er.mode == field::ErMode::JointVelocity);
  CHECK(v.params.er.er_min == Approx(0.03));
  CHECK(v.params.er.ve_max == Approx(0.3));
  CHECK(v.nearest == NearestMethod::Thesis);
  CHECK(m.voxel_size == Approx(0.05));
  CHECK(m.max_points == 500000);
  // The result builds a controller.
  ControllerConfig cc;
  cc.capsules = caps;
  cc.platform = pf;
  cc.vf2 = v.params;
  cc.nearest = v.nearest;
  CHECK_NOTHROW(Controller(cc));
}

TEST_CASE("field config: default pairs follow self_min_gap") {
  Doc d("[capsules]\nself_min_gap = 3\n");
  auto s = d.section("capsules");
  const auto caps = read_capsules(s, thesis_vm6083_model());
  REQUIRE(d.diag.ok());
  // 8 capsules, pairs with j − i ≥ 3: 5 + 4 + 3 + 2 + 1 = 15
  CHECK(caps.count == 8);
  CHECK(caps.pair_count == 15);
}

namespace {
std::string first_error_of(const std::string& section, const std::string& body) {
  // Arrays of tables ([[capsules.link]]) create their section themselves; plain keys get a header.
  const std::string text = body.rfind("[[", 0) == 0 ? body : "[" + section + "]\n" + body;
  Doc d(text);
  auto s = d.section(section.c_str());
  if (section == "capsules") (void)read_capsules(s, thesis_vm6083_model());
  if (section == "platform") (void)read_platform(s);
  if (section == "vf2") (void)read_vf2(s);
  if (section == "map") (void)read_map(s);
  if (section == "coverage") (void)read_coverage(s);
  REQUIRE_FALSE(d.diag.ok());
  return format(d.diag.errors.front());
}
}  // namespace

TEST_CASE("field config: bad values are reported with key, line and value") {
  SECTION("negative radius") {
    const auto e = first_error_of("capsules", "[[capsules.link]]\nframe_a = 1\nframe_b = 3\nlink = 3\nradius_mm = -5\n");
    CHECK_THAT(e, Catch::Contains("capsules.link[0].radius_mm") && Catch::Contains("-5") && Catch::Contains("(0"));
  }
  SECTION("frame outside the model") {
    const auto e = first_error_of("capsules", "[[capsules.link]]\nframe_a = 1\nframe_b = 30\nlink = 3\nradius_mm = 50\n");
    CHECK_THAT(e, Catch::Contains("frame_b") && Catch::Contains("30"));
  }
  SECTION("missing required key") {
    const auto e = first_error_of("capsules", "[[capsules.link]]\nframe_a = 1\nlink = 3\nradius_mm = 50\n");
    CHECK_THAT(e, Catch::Contains("frame_b"));
  }
  SECTION("unknown shape") {
    const auto e = first_error_of("capsules",
                                  "[[capsules.link]]\nframe_a = 1\nframe_b = 3\nlink = 3\nradius_mm = 50\nshape = \"cube\"\n");
    CHECK_THAT(e, Catch::Contains("shape") && Catch::Contains("cube"));
  }
  SECTION("K_p not above 1") {
    const auto e = first_error_of("capsules",
                                  "[[capsules.link]]\nframe_a = 1\nframe_b = 3\nlink = 3\nradius_mm = 50\nk_p = 1.0\n");
    CHECK_THAT(e, Catch::Contains("k_p"));
  }
  SECTION("pair naming an unknown capsule") {
    const auto e = first_error_of("capsules", "[[capsules.pair]]\na = \"turret\"\nb = \"tail\"\n");
    CHECK_THAT(e, Catch::Contains("capsules.pair[0].b") && Catch::Contains("tail"));
  }
  SECTION("a capsule paired with itself") {
    const auto e = first_error_of("capsules", "[[capsules.pair]]\na = \"turret\"\nb = \"turret\"\n");
    CHECK_THAT(e, Catch::Contains("itself"));
  }
  SECTION("misspelt key") {
    const auto e = first_error_of("capsules", "[[capsules.link]]\nframe_a = 1\nframe_b = 3\nlink = 3\nradius = 50\n");
    CHECK_THAT(e, Catch::Contains("radius"));
  }
  SECTION("platform max below min") {
    const auto e = first_error_of("platform", "min_mm = [0, 0, 0]\nmax_mm = [100, -100, 50]\n");
    CHECK_THAT(e, Catch::Contains("max_mm") && Catch::Contains("axis y"));
  }
  SECTION("Er floor of zero") {
    const auto e = first_error_of("vf2", "er_min_mm = 0\n");
    CHECK_THAT(e, Catch::Contains("er_min_mm") && Catch::Contains("0"));
  }
  SECTION("Er ceiling below floor") {
    const auto e = first_error_of("vf2", "er_min_mm = 80\ner_max_mm = 50\n");
    CHECK_THAT(e, Catch::Contains("er_max_mm") && Catch::Contains("50"));
  }
  SECTION("unknown Er mode") {
    const auto e = first_error_of("vf2", "er_mode = \"fast\"\n");
    CHECK_THAT(e, Catch::Contains("er_mode") && Catch::Contains("fast"));
  }
  SECTION("epsilon0 out of range") {
    const auto e = first_error_of("vf2", "epsilon0 = 0\n");
    CHECK_THAT(e, Catch::Contains("epsilon0"));
  }
  SECTION("a string where a number belongs") {
    const auto e = first_error_of("vf2", "k_f_n = \"strong\"\n");
    CHECK_THAT(e, Catch::Contains("k_f_n") && Catch::Contains("strong"));
  }
  SECTION("grid larger than max_voxels") {
    const auto e = first_error_of("map", "voxel_mm = 10\nmax_voxels = 1000\n");
    CHECK_THAT(e, Catch::Contains("max_voxels") && Catch::Contains("1000"));
  }
  SECTION("empty bounds") {
    const auto e = first_error_of("map", "bounds_min_mm = [0, 0, 0]\nbounds_max_mm = [1000, 0, 1000]\n");
    CHECK_THAT(e, Catch::Contains("bounds_max_mm"));
  }
}

TEST_CASE("field config: [coverage] in edge units, defaults, and bad values named (issue 20)") {
  {
    Doc d("");
    auto s = d.section("coverage");
    const CoverageConfig c = read_coverage(s);
    REQUIRE(d.diag.ok());
    CHECK(c.enabled);
    CHECK(c.spread == Approx(20.0 * kDegToRad));
    CHECK(c.target_dwell == 300.0);
    CHECK(c.voxel == Approx(0.025));
  }
  {
    Doc d("[coverage]\nspread_deg = 30\ntarget_dwell_s_per_m2 = 240\nvoxel_mm = 20\ndepth_mm = 40\nover_blast_factor = 2.5\nmax_voxels = 5000\nenabled = false\n");
    auto s = d.section("coverage");
    const CoverageConfig c = read_coverage(s);
    INFO(d.errors());
    REQUIRE(d.diag.ok());
    CHECK_FALSE(c.enabled);
    CHECK(c.spread == Approx(30.0 * kDegToRad));
    CHECK(c.target_dwell == 240.0);
    CHECK(c.voxel == Approx(0.020));
    CHECK(c.depth == Approx(0.040));
    CHECK(c.over_blast_factor == 2.5);
    CHECK(c.max_voxels == 5000);
  }
  CHECK_THAT(first_error_of("coverage", "spread_deg = 0\n"), Catch::Contains("coverage.spread_deg") && Catch::Contains("0"));
  CHECK_THAT(first_error_of("coverage", "spread_deg = 180\n"), Catch::Contains("coverage.spread_deg") && Catch::Contains("180"));
  CHECK_THAT(first_error_of("coverage", "target_dwell_s_per_m2 = 0\n"), Catch::Contains("coverage.target_dwell_s_per_m2"));
  CHECK_THAT(first_error_of("coverage", "over_blast_factor = 1\n"), Catch::Contains("coverage.over_blast_factor"));
  CHECK_THAT(first_error_of("coverage", "voxel_mm = 1\n"), Catch::Contains("coverage.voxel_mm") && Catch::Contains("1"));
  CHECK_THAT(first_error_of("coverage", "spread = 20\n"), Catch::Contains("coverage.spread"));  // misspelt key
}
