// Workspace mapping (4.22)–(4.29) and the scenarios of Fig. 4.11 a–d and Fig. 4.12–4.13.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "vf2/core/haptic/random.hpp"
#include "vf2/core/haptic/workspace.hpp"

using namespace vf2;
using namespace vf2::haptic;

namespace {
constexpr double kDt = 1e-3;

WorkspaceParams plain() {
  WorkspaceParams p;
  p.scaling_enabled = p.drifting_enabled = p.edge_motion_enabled = false;
  p.k_sc_initial = 25.0;
  return p;
}

// Largest world step the cursor may take in one tick: hand motion × k_sc, drift and edge velocity.
double allowed_step(const WorkspaceParams& p, double hand_step, double hand_speed) {
  return p.k_sc_max * hand_step + (p.k_dp * p.k_sc_max * hand_speed + p.k_em_m_per_s) * kDt + 1e-12;
}
}  // namespace

TEST_CASE("haptic: (4.22) camera rotation Rz(yaw)·Rx(pitch)·Ry(roll)", "[haptic][workspace]") {
  CHECK(camera_rotation(0, 0, 0).isApprox(Mat3::Identity()));
  // yaw 90°: x → y
  CHECK((camera_rotation(kPi / 2, 0, 0) * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
  // pitch 90° about x: y → z
  CHECK((camera_rotation(0, kPi / 2, 0) * Vec3::UnitY()).isApprox(Vec3::UnitZ(), 1e-12));
  // roll 90° about y: z → x
  CHECK((camera_rotation(0, 0, kPi / 2) * Vec3::UnitZ()).isApprox(Vec3::UnitX(), 1e-12));
  // order: yaw 90° then pitch 90° (applied right to left: pitch first): y → z → z (yaw keeps z)
  CHECK((camera_rotation(kPi / 2, kPi / 2, 0) * Vec3::UnitY()).isApprox(Vec3::UnitZ(), 1e-12));
  // and x → x (pitch) → y (yaw)
  CHECK((camera_rotation(kPi / 2, kPi / 2, 0) * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
}

TEST_CASE("haptic: (4.25)/(4.26) cursor = origin + k_sc·R·h_p_a, direction (4.24)", "[haptic][workspace]") {
  WorkspaceParams p = plain();
  p.yaw_rad = kPi / 2;
  p.initial_origin_m = Vec3{1, 2, 3};
  WorkspaceMapper m(p);
  REQUIRE(m.update(Vec3{0.01, 0, 0}, Vec3::UnitX(), kDt) == Status::Ok);
  CHECK(m.state().cursor_world.isApprox(Vec3{1, 2.25, 3}, 1e-12));
  CHECK(m.state().direction_world.isApprox(Vec3::UnitY(), 1e-12));
  // 3-DOF device: zero direction
  REQUIRE(m.update(Vec3{0.01, 0, 0}, Vec3::Zero(), kDt) == Status::Ok);
  CHECK(m.state().direction_world.isZero(0.0));
  CHECK(m.to_device(Vec3::UnitY()).isApprox(Vec3::UnitX(), 1e-12));
  CHECK(m.state().g_h() == Approx(0.04));  // (5.10)
}

TEST_CASE("haptic: place_cursor before the first sample holds wherever the grip starts", "[haptic][workspace]") {
  WorkspaceMapper m(plain());
  m.place_cursor(Vec3{1, 2, 3});
  REQUIRE(m.update(Vec3{0.02, -0.01, 0.03}, Vec3::Zero(), kDt) == Status::Ok);
  CHECK(m.state().cursor_world.isApprox(Vec3{1, 2, 3}, 1e-12));
  m.place_cursor(Vec3{0, 0, 0});  // later placements use the current grip
  CHECK(m.state().cursor_world.isZero(0.0));
  REQUIRE(m.update(Vec3{0.02, -0.01, 0.03}, Vec3::Zero(), kDt) == Status::Ok);
  CHECK(m.state().cursor_world.isZero(1e-12));
}

TEST_CASE("haptic: non-finite grip samples are refused and the state held", "[haptic][workspace]") {
  WorkspaceMapper m(plain());
  REQUIRE(m.update(Vec3{0.01, 0, 0}, Vec3::Zero(), kDt) == Status::Ok);
  const Vec3 before = m.state().cursor_world;
  CHECK(m.update(Vec3{std::nan(""), 0, 0}, Vec3::Zero(), kDt) == Status::NonFiniteInput);
  CHECK(m.update(Vec3{0, 0, 0}, Vec3::Zero(), -1.0) == Status::NonFiniteInput);
  CHECK(m.state().cursor_world == before);
}

TEST_CASE("haptic: velocity filter: first-order, cut-off f_c, time constant 1/(2π f_c)", "[haptic][workspace]") {
  WorkspaceParams p = plain();
  p.filter_cutoff_hz = 15.0;
  WorkspaceMapper m(p);
  const double v = 0.1;
  const double tau = 1.0 / (2 * kPi * 15.0);  // 10.61 ms
  double x = 0.0;
  REQUIRE(m.update(Vec3::Zero(), Vec3::Zero(), kDt) == Status::Ok);
  const int n = static_cast<int>(std::round(tau / kDt));  // 11 ticks
  for (int i = 0; i < n; ++i) {
    x += v * kDt;
    REQUIRE(m.update(Vec3{x, 0, 0}, Vec3::Zero(), kDt) == Status::Ok);
  }
  // After ≈ one time constant a ramp's speed estimate is ≈ 1 − e^{−11 ms/10.61 ms} = 64.5 %.
  const double alpha = 1.0 - std::exp(-2 * kPi * 15.0 * kDt);
  CHECK(m.state().hand_velocity.x() == Approx(v * (1.0 - std::pow(1.0 - alpha, n))).epsilon(1e-9));
  CHECK(m.state().hand_velocity.x() / v == Approx(0.645).margin(0.01));
}

TEST_CASE("haptic: encoder-quantised cursor at v_ht does not make scaling chatter", "[haptic][workspace]") {
  // Falcon ≥ 400 dpi: one count = 25.4 mm/400 = 63.5 µm. Hand at exactly v_ht for 5 s.
  const double count = 0.0254 / 400.0;
  auto switches = [&](double cutoff_hz, double hysteresis) {
    WorkspaceParams p;
    p.filter_cutoff_hz = cutoff_hz;
    p.v_hysteresis_m_per_s = hysteresis;
    p.edge_motion_enabled = false;
    WorkspaceMapper m(p);
    int toggles = 0;
    bool last = false;
    for (int i = 0; i < 5000; ++i) {
      const double x = -0.03 + p.v_ht_m_per_s * kDt * i * 0.999;  // hovering just under v_ht
      const double quantised = std::floor(x / count) * count;
      REQUIRE(m.update(Vec3{quantised, 0, 0}, Vec3::Zero(), kDt) == Status::Ok);
      if (i > 200 && m.state().fast != last) ++toggles;
      last = m.state().fast;
    }
    return toggles;
  };
  const int raw = switches(5000.0, 0.0);       // practically no filter, no band
  const int filtered = switches(15.0, 0.005);  // defaults
  CHECK(raw > 100);
  CHECK(filtered == 0);
}

TEST_CASE("haptic: Fig. 4.11 a: fast hand → workspace scales up and drifts, cursor continuous", "[haptic][workspace]") {
  WorkspaceParams p;  // defaults: k_sc 25 ∈ [11.1, 43.5]
  p.edge_motion_enabled = false;
  WorkspaceMapper m(p);
  const double v = 0.2;  // m/s, four times v_ht
  Vec3 h{-0.04, 0, 0};
  REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  Vec3 last_cursor = m.state().cursor_world;
  const Vec3 origin0 = m.state().origin_world;
  double max_step = 0.0;
  for (int i = 0; i < 300; ++i) {  // 60 mm of hand travel
    h.x() += v * kDt;
    REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
    const double step = (m.state().cursor_world - last_cursor).norm();
    max_step = std::max(max_step, step);
    REQUIRE(step <= allowed_step(p, v * kDt, v));
    last_cursor = m.state().cursor_world;
  }
  CHECK(m.state().fast);
  CHECK(m.state().k_sc > 25.0);
  CHECK(m.state().origin_world.x() > origin0.x());  // drifted along the motion
  // dk_sc/dt = k_sp·‖v‖ = 200·0.2 = 40/s once the filter has settled
  CHECK(m.state().k_sc_rate == Approx(40.0).epsilon(0.02));
}

TEST_CASE("haptic: Fig. 4.11 b: at k_sc_max the workspace only drifts", "[haptic][workspace]") {
  WorkspaceParams p;
  p.edge_motion_enabled = false;
  p.k_sc_initial = p.k_sc_max;
  WorkspaceMapper m(p);
  const double v = 0.2;
  Vec3 h{-0.04, 0, 0};
  REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  for (int i = 0; i < 100; ++i) { h.x() += v * kDt; REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok); }
  const Vec3 o1 = m.state().origin_world;
  const Vec3 c1 = m.state().cursor_world;
  for (int i = 0; i < 100; ++i) { h.x() += v * kDt; REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok); }
  CHECK(m.state().k_sc == p.k_sc_max);
  CHECK(m.state().k_sc_rate == 0.0);
  // Over 0.1 s: drift k_dp·k_sc·v·t = 0.5·43.5·0.2·0.1 = 0.435 m; hand 43.5·0.02 = 0.87 m.
  CHECK((m.state().origin_world - o1).x() == Approx(0.435).epsilon(0.01));
  CHECK((m.state().cursor_world - c1).x() == Approx(0.435 + 0.87).epsilon(0.01));
}

TEST_CASE("haptic: Fig. 4.11 c: grip held at the edge → the cursor keeps moving at k_em", "[haptic][workspace]") {
  WorkspaceParams p;
  p.scaling_enabled = p.drifting_enabled = false;
  p.yaw_rad = kPi / 2;  // device x = world y
  WorkspaceMapper m(p);
  const Vec3 h{0.046, 0, 0};  // 92 % of the 50 mm radius: beyond 90 %
  REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  const Vec3 c0 = m.state().cursor_world;
  for (int i = 0; i < 1000; ++i) REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  CHECK(m.state().edge_active);
  // 1 s at k_em = 0.1 m/s along world +y
  CHECK((m.state().cursor_world - c0).isApprox(Vec3{0, 0.1, 0}, 1e-9));
  // Inside 90 % nothing moves
  const Vec3 inside{0.044, 0, 0};
  REQUIRE(m.update(inside, Vec3::Zero(), kDt) == Status::Ok);
  REQUIRE(m.update(inside, Vec3::Zero(), kDt) == Status::Ok);
  const Vec3 c1 = m.state().cursor_world;
  REQUIRE(m.update(inside, Vec3::Zero(), kDt) == Status::Ok);
  CHECK_FALSE(m.state().edge_active);
  CHECK(m.state().cursor_world == c1);
  // The threshold is configurable
  p.edge_fraction = 0.8;
  WorkspaceMapper m2(p);
  REQUIRE(m2.update(inside, Vec3::Zero(), kDt) == Status::Ok);
  CHECK(m2.state().edge_active);
}

TEST_CASE("haptic: Fig. 4.11 d: hand stops → workspace scales down about the cursor, no jump", "[haptic][workspace]") {
  WorkspaceParams p;  // k_sc_initial 25, k_sn = −20/s
  p.edge_motion_enabled = false;
  WorkspaceMapper m(p);
  Vec3 h{-0.04, 0, 0};
  REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  for (int i = 0; i < 300; ++i) {  // 0.2 m/s for 0.3 s: the workspace enlarges
    h.x() += 0.2 * kDt;
    REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  }
  const double k_peak = m.state().k_sc;
  REQUIRE(k_peak > 30.0);
  // The hand stops off-centre: an uncompensated scale change would move the cursor. The filter needs
  // a few ticks to see the stop; from then on the cursor must not move at all.
  for (int i = 0; i < 100; ++i) REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  REQUIRE_FALSE(m.state().fast);
  const double k_stopped = m.state().k_sc;
  const Vec3 c0 = m.state().cursor_world;
  // Contraction at k_sn = −20/s from k_stopped to the original 25 takes (k_stopped − 25)/20 s.
  const int ticks_to_original = static_cast<int>(std::ceil((k_stopped - 25.0) / 20.0 / kDt));
  for (int i = 0; i < ticks_to_original - 1; ++i) {
    REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
    REQUIRE((m.state().cursor_world - c0).norm() < 1e-12);
    REQUIRE(m.state().k_sc > 25.0);
  }
  for (int i = 0; i < 2000; ++i) {  // and then it stays at the original size, not k_sc_min
    REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
    REQUIRE((m.state().cursor_world - c0).norm() < 1e-12);
  }
  CHECK(m.state().k_sc == 25.0);
  CHECK(m.state().k_sc_rate == 0.0);
}

TEST_CASE("haptic: (4.27) contraction stops at the original size k_sc_initial, never at k_sc_min", "[haptic][workspace]") {
  // Regression: the k_sn branch used to run on down to k_sc_min (11.1), shrinking the workspace to
  // less than half of the size the operator started with.
  for (const double k0 : {11.1, 18.0, 25.0, 43.5}) {
    WorkspaceParams p;
    p.k_sc_initial = k0;
    p.edge_motion_enabled = false;
    WorkspaceMapper m(p);
    const Vec3 h{0.01, 0.02, -0.01};
    for (int i = 0; i < 3000; ++i) REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);  // grip at rest, 3 s
    INFO("k_sc_initial " << k0);
    CHECK(m.state().k_sc == k0);
    CHECK(m.state().k_sc_rate == 0.0);
  }
  // Expansion still stops at k_sc_max, and the way back ends at k_sc_initial exactly.
  WorkspaceParams p;
  p.edge_motion_enabled = false;
  p.drifting_enabled = false;
  WorkspaceMapper m(p);
  double x = -0.045;
  REQUIRE(m.update(Vec3{x, 0, 0}, Vec3::Zero(), kDt) == Status::Ok);
  double k_peak = 0.0;
  for (int i = 0; i < 450; ++i) {  // 0.2 m/s: +40/s once filtered, 25 → 43.5 in ≈ 0.47 s
    x += 0.2 * kDt;
    REQUIRE(m.update(Vec3{x, 0, 0}, Vec3::Zero(), kDt) == Status::Ok);
    k_peak = std::max(k_peak, m.state().k_sc);
  }
  CHECK(k_peak > 40.0);
  CHECK(k_peak <= p.k_sc_max);
  for (int i = 0; i < 2000; ++i) REQUIRE(m.update(Vec3{x, 0, 0}, Vec3::Zero(), kDt) == Status::Ok);
  CHECK(m.state().k_sc == p.k_sc_initial);
}

TEST_CASE("haptic: re-seat after the grip moved unobserved: no cursor jump, no speed spike", "[haptic][workspace]") {
  // Outside Teleop the controller re-seats the cursor on the end-effector every tick and does not
  // update the mapping; the operator may move the grip meanwhile. Entering Teleop again must start
  // with the cursor on the placed point and the hand at rest — the grip's unobserved travel is no
  // motion of the cursor and no hand speed.
  WorkspaceParams p;
  p.yaw_rad = 0.4;
  p.edge_motion_enabled = false;
  WorkspaceMapper m(p);
  Vec3 h{0.0, 0.0, 0.0};
  REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  for (int i = 0; i < 200; ++i) REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  const double k_before = m.state().k_sc;
  // Teleop ends; the grip travels 30 mm while the mapper is not updated; re-seat on a new point.
  const Vec3 spot{1.1, -0.3, 0.7};
  for (int i = 0; i < 50; ++i) m.place_cursor(spot);
  CHECK(m.state().cursor_world.isApprox(spot, 1e-12));
  h = Vec3{0.03, -0.01, 0.005};
  REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  CHECK((m.state().cursor_world - spot).norm() < 1e-12);  // was k_sc·R·(30 mm) = 0.8 m away
  CHECK(m.state().hand_velocity.isZero(0.0));
  CHECK_FALSE(m.state().fast);
  CHECK(m.state().k_sc == k_before);
  // From here the cursor follows the hand continuously: 10 µm of hand (slow) → k_sc·10 µm of cursor.
  const Vec3 c1 = m.state().cursor_world;
  h.x() += 1e-5;
  REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  REQUIRE_FALSE(m.state().fast);
  CHECK((m.state().cursor_world - c1).norm() == Approx(m.state().k_sc * 1e-5).epsilon(1e-6));
}

TEST_CASE("haptic: changing 0_p_h or k_sc never makes the cursor jump (random scenario)", "[haptic][workspace]") {
  WorkspaceParams p;
  p.yaw_rad = 0.3;
  p.pitch_rad = -0.4;
  p.roll_rad = 0.2;
  WorkspaceMapper m(p);
  Vec3 h = Vec3::Zero();
  REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  Vec3 last = m.state().cursor_world;
  double t = 0.0;
  for (int i = 0; i < 20000; ++i) {
    t += kDt;
    // bursts of fast motion, pauses, and excursions to the edge (Fig. 4.12/4.13 style speed profile)
    const double speed_gain = std::sin(t * 1.3) > 0.3 ? 1.0 : 0.05;
    const Vec3 h_new{0.047 * std::sin(t * 2.1), 0.03 * std::cos(t * 1.7), 0.02 * std::sin(t * 0.9)};
    h += speed_gain * (h_new - h);
    const Vec3 h_prev = m.state().cursor_world;
    (void)h_prev;
    REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
    const double step = (m.state().cursor_world - last).norm();
    const double hand_speed = m.state().hand_velocity.norm();
    REQUIRE(step <= p.k_sc_max * 0.005 + (p.k_dp * p.k_sc_max * hand_speed + p.k_em_m_per_s) * kDt);
    last = m.state().cursor_world;
    REQUIRE(m.state().k_sc >= p.k_sc_initial);  // never smaller than the original workspace
    REQUIRE(m.state().k_sc <= p.k_sc_max);
  }
}

TEST_CASE("haptic: Fig. 4.12/4.13: fast phase enlarges, slow phase shrinks and stays small", "[haptic][workspace]") {
  WorkspaceParams p;
  p.edge_motion_enabled = false;
  WorkspaceMapper m(p);
  Vec3 h{-0.045, 0, 0};
  REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  double k_peak = 0.0;
  for (int i = 0; i < 400; ++i) {  // a → b: 0.2 m/s, above v_ht
    h.x() += 0.2 * kDt;
    REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
    k_peak = std::max(k_peak, m.state().k_sc);
  }
  CHECK(k_peak > 35.0);
  for (int i = 0; i < 3000; ++i) {  // then 0.02 m/s, under v_ht
    h.x() -= 0.02 * kDt;
    REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  }
  // "returns to the original size" (Fig. 4.12 b), "remains small" (Fig. 4.13): k_sc_initial.
  CHECK(m.state().k_sc == p.k_sc_initial);
  CHECK_FALSE(m.state().fast);
}

namespace {
// Independent of the mapper: the filtered speed after one clamped step of v0 decays as α·v0·(1−α)^k;
// the drift (4.28) and the expansion (4.27) integrate it while the branch is fast (above v_ht + band
// on entry, until below v_ht − band). Returns Σ speed·dt over the fast ticks.
double fast_travel_after_one_step(double v0, const WorkspaceParams& p) {
  const double alpha = 1.0 - std::exp(-2.0 * kPi * p.filter_cutoff_hz * kDt);
  double speed = alpha * v0;
  bool fast = speed > p.v_ht_m_per_s + p.v_hysteresis_m_per_s;
  double travel = 0.0;
  for (int k = 0; k < 10000 && fast; ++k) {
    travel += speed * kDt;
    speed *= 1.0 - alpha;
    fast = !(speed < p.v_ht_m_per_s - p.v_hysteresis_m_per_s);
  }
  return travel;
}
}  // namespace

TEST_CASE("haptic: (4.28) a 10 mm grip jump in one 1 ms tick drifts the origin by at most what 3 m/s allows",
          "[haptic][workspace][bounds]") {
  // Hand-worked: the 10 m/s difference quotient is clamped to max_hand_speed = 3 m/s, so the hand travel
  // the filter releases is 3 m/s · 1 ms = 3 mm in total; (4.28) drifts the origin by k_dp·k_sc·(that part
  // of it spent in the fast branch). α = 1 − e^{−2π·15·0.001} = 0.0899428; first speed α·3 = 0.26983 m/s,
  // fast until it decays below 45 mm/s: 20 ticks, Σ speed·dt = 3 mm·(1 − 0.910057^20) = 2.54449 mm, drift
  // 0.5·25·2.54449 mm = 31.806 mm. Bound: k_dp·k_sc·v_max·dt = 0.5·25·3 mm = 37.5 mm. (Without the clamp:
  // 10 m/s → 9.51 mm of fast travel, 118.9 mm of drift — and a 100 mm jump drifted it by over a metre.)
  WorkspaceParams p;
  p.scaling_enabled = false;
  p.edge_motion_enabled = false;
  p.k_sc_initial = 25.0;
  REQUIRE(p.max_hand_speed_m_per_s == 3.0);
  WorkspaceMapper m(p);
  for (int i = 0; i < 200; ++i) REQUIRE(m.update(Vec3::Zero(), Vec3::Zero(), kDt) == Status::Ok);
  const Vec3 origin0 = m.state().origin_world;
  const Vec3 jumped{0.010, 0.0, 0.0};
  double top_speed = 0.0;
  for (int i = 0; i < 2000; ++i) {
    REQUIRE(m.update(jumped, Vec3::Zero(), kDt) == Status::Ok);
    top_speed = std::max(top_speed, m.state().hand_velocity.norm());
  }
  const double drift = (m.state().origin_world - origin0).norm();
  CHECK(fast_travel_after_one_step(3.0, p) == Approx(2.54449e-3).epsilon(1e-5));
  CHECK(drift == Approx(0.031806).epsilon(1e-4));
  CHECK(drift == Approx(p.k_dp * 25.0 * fast_travel_after_one_step(3.0, p)).epsilon(1e-9));
  CHECK(drift <= p.k_dp * 25.0 * 3.0 * kDt);
  CHECK(top_speed == Approx(0.0899428 * 3.0).epsilon(1e-5));  // the clamped step, once through the filter
  CHECK_FALSE(m.state().fast);
  // The position mapping (4.25) itself still follows the grip: the HapticLoop's guard refuses such a step.
  CHECK((m.state().cursor_world - m.state().origin_world).isApprox(25.0 * jumped, 1e-12));
}

TEST_CASE("haptic: (4.27) a 10 mm grip jump in one tick enlarges k_sc by at most k_sp·v_max·dt",
          "[haptic][workspace][bounds]") {
  // Hand-worked as above: k_sc grows by k_sp·Σ speed·dt over the fast ticks = 200·2.54449 mm = 0.50890,
  // bound k_sp·v_max·dt = 200·3 mm = 0.6; then (4.27) contracts it back to the original 25.
  WorkspaceParams p;
  p.drifting_enabled = false;
  p.edge_motion_enabled = false;
  p.k_sc_initial = 25.0;
  WorkspaceMapper m(p);
  for (int i = 0; i < 200; ++i) REQUIRE(m.update(Vec3::Zero(), Vec3::Zero(), kDt) == Status::Ok);
  const Vec3 jumped{0.0, -0.006, 0.008};  // 10 mm
  double k_peak = 0.0;
  Vec3 cursor_after_jump = Vec3::Zero();
  for (int i = 0; i < 2000; ++i) {
    REQUIRE(m.update(jumped, Vec3::Zero(), kDt) == Status::Ok);
    if (i == 0) cursor_after_jump = m.state().cursor_world;
    k_peak = std::max(k_peak, m.state().k_sc);
    REQUIRE(m.state().hand_velocity.norm() <= p.max_hand_speed_m_per_s);
  }
  CHECK(k_peak == Approx(25.0 + 200.0 * 2.54449e-3).epsilon(1e-5));
  CHECK(k_peak <= 25.0 + p.k_sp_per_m * p.max_hand_speed_m_per_s * kDt);
  CHECK(m.state().k_sc == 25.0);
  // Scaling happens about the cursor: after the jump tick the cursor stays put while k_sc changes.
  CHECK((m.state().cursor_world - cursor_after_jump).norm() < 1e-12);
}

TEST_CASE("haptic: the hand-speed bound leaves physical motion untouched and can be disabled",
          "[haptic][workspace][bounds]") {
  // 2.9 m/s (under the 3 m/s bound) is filtered as before; with the bound off a 10 m/s step is not clamped.
  const double alpha = 1.0 - std::exp(-2.0 * kPi * 15.0 * kDt);
  WorkspaceParams p = plain();
  WorkspaceMapper m(p);
  REQUIRE(m.update(Vec3::Zero(), Vec3::Zero(), kDt) == Status::Ok);
  REQUIRE(m.update(Vec3{0.0029, 0, 0}, Vec3::Zero(), kDt) == Status::Ok);
  CHECK(m.state().hand_velocity.x() == Approx(alpha * 2.9).epsilon(1e-12));
  p.max_hand_speed_m_per_s = 0.0;
  WorkspaceMapper off(p);
  REQUIRE(off.update(Vec3::Zero(), Vec3::Zero(), kDt) == Status::Ok);
  REQUIRE(off.update(Vec3{0.010, 0, 0}, Vec3::Zero(), kDt) == Status::Ok);
  CHECK(off.state().hand_velocity.x() == Approx(alpha * 10.0).epsilon(1e-12));
}

TEST_CASE("haptic: whatever the grip does, (4.27)/(4.28) move at most at the physical hand speed per tick",
          "[haptic][workspace][bounds]") {
  // Random grip: slow wandering with jumps of up to 100 mm every 5–50 ticks (the adversarial jerks).
  // Every tick: filtered speed ≤ v_max; |Δk_sc| ≤ max(k_sp·v_max, |k_sn|)·dt; and, with the origin's
  // scale compensation −Δk·R·h_p_a taken out, the origin moves by at most (k_dp·k_sc·v_max + k_em)·dt.
  WorkspaceParams p;
  p.yaw_rad = 0.7;
  p.pitch_rad = -0.2;
  WorkspaceMapper m(p);
  Rng rng(42);
  Vec3 h = Vec3::Zero();
  REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
  int next_jump = 10;
  const double dk_max = std::max(p.k_sp_per_m * p.max_hand_speed_m_per_s, -p.k_sn_per_s) * kDt;
  for (int i = 0; i < 20000; ++i) {
    if (--next_jump <= 0) {
      h = Vec3(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
      next_jump = 5 + static_cast<int>(rng.uniform(0.0, 45.0));
    } else {
      h += Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * 2e-4;
    }
    const WorkspaceState before = m.state();
    REQUIRE(m.update(h, Vec3::Zero(), kDt) == Status::Ok);
    const WorkspaceState& now = m.state();
    REQUIRE(now.hand_velocity.norm() <= p.max_hand_speed_m_per_s * (1.0 + 1e-12));
    const double dk = now.k_sc - before.k_sc;
    REQUIRE(std::abs(dk) <= dk_max + 1e-12);
    const Vec3 compensation = -dk * (m.rotation() * h);
    const double drift = (now.origin_world - before.origin_world - compensation).norm();
    REQUIRE(drift <= (p.k_dp * now.k_sc * p.max_hand_speed_m_per_s + p.k_em_m_per_s) * kDt + 1e-12);
  }
}
