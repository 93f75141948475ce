// [haptic], [workspace], [hfsc], [operator_model] readers: defaults, unit conversion at the edge and
// clear diagnostics (file, line, key, value, what is allowed) for every kind of bad value.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <optional>
#include <string>

#include "vf2/config/config.hpp"
#include "vf2/config/haptic_config.hpp"

using namespace vf2;
using namespace vf2::config;

namespace {
struct Doc {
  Diagnostics diag;
  std::optional<toml::table> table;
  explicit Doc(const std::string& text) { table = parse_toml(text, "test.toml", diag); }
  Section section(const char* name) {
    const toml::table* t = table ? (*table)[name].as_table() : nullptr;
    const std::int64_t line = t ? t->source().begin.line : 0;
    return Section(t, name, "test.toml", &diag, nullptr, line);
  }
  std::string first_error() const { return diag.errors.empty() ? std::string() : format(diag.errors.front()); }
};
}  // namespace

TEST_CASE("absent sections give the documented defaults", "[config][haptic]") {
  Doc d("");
  Section h = d.section("haptic"), w = d.section("workspace"), f = d.section("hfsc"), o = d.section("operator_model");
  const HapticConfig hc = read_haptic(h);
  const WorkspaceConfig wc = read_workspace(w);
  const HfscConfig fc = read_hfsc(f);
  const OperatorModelConfig oc = read_operator_model(o);
  INFO(d.diag.to_string());
  REQUIRE(d.diag.ok());
  CHECK(hc.device == haptic::DeviceKind::ThreeDof);
  CHECK(hc.limits.capacity_N.x() == Approx(0.7 * 9.80665));
  CHECK(hc.limits.capacity_N.z() == Approx(1.8 * 9.80665));
  CHECK(hc.six_dof.stream_length_m == Approx(0.3));
  CHECK(wc.params.k_sc_initial == 25.0);
  CHECK(wc.params.edge_fraction == 0.9);
  CHECK(wc.params.v_ht_m_per_s == Approx(0.05));
  CHECK(fc.params.path_width_m == Approx(0.04));
  CHECK(fc.params.xhm.k_pw_s_per_N * 9.80665 == Approx(2.3e-3 / (2 * kPi * 0.3)));  // (5.17) per rev/s, not 0.00767
  CHECK(fc.params.xhm.sigma0_m == Approx(0.0005675));
  CHECK(oc.params.path.radius_m == Approx(0.375));
  CHECK(oc.params.path.kind == haptic::TaskPathKind::CircularTrack);
  // defaults are passive: 40·43.5 = 1740 N/m < 2·1/0.001
  CHECK(check_haptic_passivity(hc, wc, d.diag, "test.toml").passive);
  CHECK(d.diag.warnings.empty());
}

TEST_CASE("thesis units are converted at the edge", "[config][haptic]") {
  Doc d(R"(
[haptic]
device = "six_dof_force3"
capacity_kgf = [0.5, 0.6, 1.4]
stream_length_mm = 250
jump_allowance_mm = 1.5
[workspace]
camera_yaw_deg = 90
origin_mm = [100, 200, 300]
v_ht_mm_s = 80
k_em_mm_s = 50
workspace_radius_mm = 60
[hfsc]
path_width_mm = 20
sigma0_mm = 1.0
max_force_kgf = 0.3
[operator_model]
path = "point_to_point"
waypoints = [ { u_mm = 0, v_mm = 0 }, { u_mm = 100, v_mm = 0 }, { u_mm = 100, v_mm = 50 } ]
seed = 77
)");
  Section h = d.section("haptic"), w = d.section("workspace"), f = d.section("hfsc"), o = d.section("operator_model");
  const HapticConfig hc = read_haptic(h);
  const WorkspaceConfig wc = read_workspace(w);
  const HfscConfig fc = read_hfsc(f);
  const OperatorModelConfig oc = read_operator_model(o);
  INFO(d.diag.to_string());
  REQUIRE(d.diag.ok());
  CHECK(hc.device == haptic::DeviceKind::SixDofForce3);
  CHECK(hc.limits.capacity_N.isApprox(Vec3{0.5, 0.6, 1.4} * 9.80665));
  CHECK(hc.six_dof.stream_length_m == Approx(0.25));
  CHECK(hc.limits.jump_allowance_m == Approx(0.0015));
  CHECK(wc.params.yaw_rad == Approx(kPi / 2));
  CHECK(wc.params.initial_origin_m.isApprox(Vec3{0.1, 0.2, 0.3}));
  CHECK(wc.params.v_ht_m_per_s == Approx(0.08));
  CHECK(wc.params.k_em_m_per_s == Approx(0.05));
  CHECK(wc.params.workspace_radius_m == Approx(0.06));
  CHECK(fc.params.path_width_m == Approx(0.02));
  CHECK(fc.params.xhm.sigma0_m == Approx(0.001));
  CHECK(fc.params.max_force_N == Approx(0.3 * 9.80665));
  CHECK(oc.params.path.kind == haptic::TaskPathKind::PointToPoint);
  CHECK(oc.params.path.waypoint_count == 3);
  CHECK(oc.params.path.waypoints_uv[1].x() == Approx(0.1));
  CHECK(oc.params.path.waypoints_uv[2].y() == Approx(0.05));
  CHECK(oc.params.seed == 77);
}

TEST_CASE("bad values are reported with file, line, key, value and what is allowed", "[config][haptic]") {
  struct Case {
    const char* text;
    const char* section;
    const char* expect;  // substring of the first error
  };
  const Case cases[] = {
      {"[haptic]\nk_vir_N_per_m = -5\n", "haptic", "test.toml:2: key 'haptic.k_vir_N_per_m' = -5"},
      {"[haptic]\ncapacity_kgf = [0.7, 0.7]\n", "haptic", "capacity_kgf"},
      {"[haptic]\ncapacity_kgf = [0.7, 0.0, 1.8]\n", "haptic", "capacity_kgf"},
      {"[haptic]\ndevice = \"omni\"\n", "haptic", "falcon | six_dof_force3 | six_dof_force6"},
      {"[haptic]\nsoft_knee = 1.5\n", "haptic", "[0.1, 0.99]"},
      {"[haptic]\nstream_length_mm = 50\n", "haptic", "stream_length_mm"},
      {"[haptic]\nperiod_s = 0\n", "haptic", "period_s"},
      {"[haptic]\nk_vir = 40\n", "haptic", "unknown key"},
      {"[workspace]\nk_sn_per_s = 5\n", "workspace", "k_sn_per_s"},
      {"[workspace]\nk_sp_per_m = 0\n", "workspace", "k_sp_per_m"},
      {"[workspace]\nk_sc_min = 50\n", "workspace", "must not exceed k_sc_max"},
      {"[workspace]\nk_sc_initial = 5\n", "workspace", "must lie in [k_sc_min, k_sc_max]"},
      {"[workspace]\nedge_fraction = 1.0\n", "workspace", "edge_fraction"},
      {"[workspace]\nv_hysteresis_mm_s = 60\n", "workspace", "must be smaller than v_ht_mm_s"},
      {"[workspace]\nscaling = \"yes\"\n", "workspace", "scaling"},
      {"[hfsc]\npath_width_mm = 2\n", "hfsc", "narrower than Z_ac·σ0"},
      {"[hfsc]\nZ_ac = 0\n", "hfsc", "Z_ac"},
      {"[hfsc]\nk_hf_N_per_mps = -1\n", "hfsc", "k_hf_N_per_mps"},
      {"[operator_model]\npath = \"spiral\"\n", "operator_model", "circle | raster | point_to_point"},
      {"[operator_model]\npath = \"point_to_point\"\n", "operator_model", "needs 2 to 64 waypoints"},
      {"[operator_model]\npath = \"raster\"\nraster_pitch_mm = 1\n", "operator_model", "at most 32 passes"},
      {"[operator_model]\naxis_u = [0, 0, 1]\naxis_v = [0, 0, 1]\n", "operator_model", "not parallel"},
      {"[operator_model]\nwaypoints = [ { u_mm = 1 } ]\n", "operator_model", "v_mm"},
      {"[operator_model]\nseed = -1\n", "operator_model", "seed"},
  };
  for (const Case& c : cases) {
    Doc d(c.text);
    Section s = d.section(c.section);
    const std::string name = c.section;
    if (name == "haptic") (void)read_haptic(s);
    else if (name == "workspace") (void)read_workspace(s);
    else if (name == "hfsc") (void)read_hfsc(s);
    else (void)read_operator_model(s);
    INFO(c.text << "→ " << d.diag.to_string());
    REQUIRE_FALSE(d.diag.ok());
    CHECK(d.first_error().find(c.expect) != std::string::npos);
    if (std::getenv("VF2_PRINT_DIAG")) WARN(d.first_error());
  }
}

TEST_CASE("a stiffness beyond the passivity bound gives a warning naming the numbers", "[config][haptic]") {
  Doc d("[haptic]\nk_vir_N_per_m = 100\ndevice_damping_Ns_per_m = 1.0\n");
  Section h = d.section("haptic"), w = d.section("workspace");
  const HapticConfig hc = read_haptic(h);
  const WorkspaceConfig wc = read_workspace(w);
  REQUIRE(d.diag.ok());
  const haptic::PassivityCheck c = check_haptic_passivity(hc, wc, d.diag, "test.toml");
  CHECK_FALSE(c.passive);
  REQUIRE(d.diag.warnings.size() == 1);
  const std::string msg = format(d.diag.warnings.front());
  INFO(msg);
  CHECK(msg.find("haptic.k_vir_N_per_m") != std::string::npos);
  CHECK(msg.find("4350") != std::string::npos);  // 100 · 43.5
  CHECK(msg.find("2000") != std::string::npos);  // 2·1/0.001
}

TEST_CASE("every key is documented with its unit and default for the reference document", "[config][haptic]") {
  Diagnostics diag;
  SchemaSink schema;
  for (const char* name : {"haptic", "workspace", "hfsc", "operator_model"}) {
    Section s(nullptr, name, "schema", &diag, &schema);
    const std::string n = name;
    if (n == "haptic") (void)read_haptic(s);
    else if (n == "workspace") (void)read_workspace(s);
    else if (n == "hfsc") (void)read_hfsc(s);
    else (void)read_operator_model(s);
  }
  REQUIRE(schema.keys.size() > 60);
  for (const KeyDoc& k : schema.keys) {
    INFO(k.path);
    CHECK_FALSE(k.doc.empty());
    CHECK_FALSE(k.allowed.empty());
  }
  auto find = [&](const std::string& path) -> const KeyDoc* {
    for (const KeyDoc& k : schema.keys)
      if (k.path == path) return &k;
    return nullptr;
  };
  const KeyDoc* cap = find("haptic.capacity_kgf");
  REQUIRE(cap != nullptr);
  CHECK(cap->unit == "kgf");
  CHECK(cap->default_value.find("0.7") != std::string::npos);
  CHECK(cap->default_value.find("1.8") != std::string::npos);
  const KeyDoc* ksn = find("workspace.k_sn_per_s");
  REQUIRE(ksn != nullptr);
  CHECK(ksn->unit == "1/s");
  CHECK(ksn->default_value == "-20");
  REQUIRE(find("hfsc.sigma0_mm") != nullptr);
  CHECK(find("hfsc.sigma0_mm")->unit == "mm");
  REQUIRE(find("operator_model.waypoints[].u_mm") != nullptr);
  CHECK(find("workspace.edge_fraction")->default_value == "0.9");
}

TEST_CASE("(3.28)/(4.7): one parameter set, the retired [haptic] keys are refused naming the replacement",
          "[config][haptic][issue17]") {
  // issue #17: haptic.k_att_N / k_s_per_m / eps0 (20 N, 400 /m) were a second set for the same equation that drove
  // nothing in the runtime. Each is refused, with the [vf2] key that replaces it.
  const LoadResult r = load_config("[haptic]\nk_att_N = 20\nk_s_per_m = 400\neps0 = 0.001\n", "old.toml");
  REQUIRE(r.diagnostics.errors.size() == 3);
  auto error_for = [&](const std::string& key) {
    for (const auto& e : r.diagnostics.errors)
      if (e.key == key) return format(e);
    return std::string("none for ") + key;
  };
  CHECK(error_for("haptic.k_att_N") ==
        "old.toml:2: key 'haptic.k_att_N' = 20: retired key: (4.7) is (3.28), one parameter set for the controller "
        "and the haptic loop; write vf2.k_att1_n (K_att, N; default 5) instead");
  CHECK(error_for("haptic.k_s_per_m") ==
        "old.toml:3: key 'haptic.k_s_per_m' = 400: retired key: (4.7) is (3.28), one parameter set for the "
        "controller and the haptic loop; write vf2.k_s_per_m (K_s, 1/m; default 200) instead");
  CHECK(error_for("haptic.eps0") ==
        "old.toml:4: key 'haptic.eps0' = 0.001: retired key: (4.7) is (3.28), one parameter set for the controller "
        "and the haptic loop; write vf2.epsilon0 (ε0; default 0.0001) instead");
  // Not in the schema any more; a typo near them is still an unknown key, not a retired one.
  const SchemaSink schema = config_schema();
  for (const auto& k : schema.keys) {
    CHECK(k.path != "haptic.k_att_N");
    CHECK(k.path != "haptic.k_s_per_m");
    CHECK(k.path != "haptic.eps0");
  }
  const LoadResult typo = load_config("[haptic]\nk_at_N = 20\n", "typo.toml");
  REQUIRE(typo.diagnostics.errors.size() == 1);
  CHECK(format(typo.diagnostics.errors[0]).find("unknown key") != std::string::npos);
}

TEST_CASE("(3.28)/(4.7): the haptic loop's attractive gains are [vf2]'s", "[config][haptic][issue17]") {
  const LoadResult d = load_config("", "empty.toml");
  REQUIRE(d.ok());
  CHECK(d.config.haptic.three_dof.attractive.k_att_N == 5.0);  // the runtime's values stay the defaults
  CHECK(d.config.haptic.three_dof.attractive.k_s_per_m == 200.0);
  CHECK(d.config.haptic.three_dof.attractive.eps0 == 1e-4);
  const LoadResult r = load_config("[vf2]\nk_att1_n = 6\nk_s_per_m = 250\nepsilon0 = 0.001\n", "v.toml");
  INFO(r.diagnostics.to_string());
  REQUIRE(r.ok());
  for (const haptic::AttractiveParams& a : {r.config.haptic.three_dof.attractive, r.config.haptic.six_dof.attractive}) {
    CHECK(a.k_att_N == r.config.vf2.params.attractive.k_att1);
    CHECK(a.k_s_per_m == 250.0);
    CHECK(a.eps0 == 0.001);
  }
  CHECK(r.config.vf2.params.attractive.k_att1 == 6.0);
}

TEST_CASE("[haptic] button roles: defaults 1/2/3, distinct, within the device's buttons (issue #17)",
          "[config][haptic][issue17][buttons]") {
  const LoadResult d = load_config("", "d.toml");
  REQUIRE(d.ok());
  CHECK(d.config.haptic.deadman_button == 1);
  CHECK(d.config.haptic.orientation_button == 2);
  CHECK(d.config.haptic.stream_button == 3);

  const LoadResult moved = load_config("[haptic]\ndeadman_button = 4\norientation_button = 1\n", "m.toml");
  INFO(moved.diagnostics.to_string());
  REQUIRE(moved.ok());
  CHECK(moved.config.haptic.deadman_button == 4);
  CHECK(moved.config.haptic.orientation_button == 1);

  // The Falcon's grip has 4 buttons; the stylus 8.
  const LoadResult five = load_config("[haptic]\nstream_button = 5\n", "f.toml");
  REQUIRE(five.diagnostics.errors.size() == 1);
  CHECK(format(five.diagnostics.errors[0]) ==
        "f.toml:2: key 'haptic.stream_button' = 5: button 5 does not exist: haptic.device = \"falcon\" has buttons 1..4");
  CHECK(load_config("[haptic]\ndevice = \"six_dof_force3\"\nstream_button = 5\n", "s.toml").ok());
  const LoadResult nine = load_config("[haptic]\ndevice = \"six_dof_force3\"\nstream_button = 9\n", "s.toml");
  REQUIRE_FALSE(nine.ok());
  CHECK(nine.diagnostics.errors[0].key == "haptic.stream_button");

  // Two roles on one button: named at the key the file wrote.
  const LoadResult same = load_config("[haptic]\norientation_button = 1\n", "o.toml");
  REQUIRE(same.diagnostics.errors.size() == 1);
  CHECK(format(same.diagnostics.errors[0]) ==
        "o.toml:2: key 'haptic.orientation_button' = 1: button 1 is also haptic.deadman_button: each role needs "
        "its own button");
  const LoadResult both = load_config("[haptic]\ndeadman_button = 3\n", "b.toml");
  REQUIRE(both.diagnostics.errors.size() == 1);
  CHECK(format(both.diagnostics.errors[0]) ==
        "b.toml:2: key 'haptic.deadman_button' = 3: button 3 is also haptic.stream_button: each role needs its own "
        "button");
}
