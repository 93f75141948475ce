// The adversarial campaign as a specification: a run is a pure function of its seed; the world-space
// attackers really put the cursor where they aim (on and behind the structure), so a 0-intrusion figure
// means the controller held, not that the attack missed; and a configuration that violates the
// no-penetration constraint (4.36) is refused by the validator before any world is built.
#include <catch2/catch.hpp>

#include <filesystem>

#include "vf2/testing/scratch_path.hpp"
#include "vf2/hil/faults_adversary.hpp"
#include "vf2/hil/faults_config.hpp"

using namespace vf2::hil::faults;

namespace {
AdversaryOptions options(const std::string& name, std::uint64_t ticks) {
  AdversaryOptions o;
  o.ticks = ticks;
  o.out_dir = vf2::testing::scratch_path("vf2_hil_adversarial_" + name);
  return o;
}
void require_clean(const AdversaryResult& r) {
  for (const auto& v : r.violations) UNSCOPED_INFO(v);
  REQUIRE(r.reached_teleop);
  REQUIRE(r.violations.empty());
  REQUIRE(r.intrusion_ticks == 0);
  REQUIRE(r.min_clearance >= 0.0);
}
const std::string kConfigDir = VF2_TEST_CONFIG_DIR;
}  // namespace

TEST_CASE("Adversarial: seed s runs attacker s mod 10, every attacker named", "[hil][adversarial]") {
  REQUIRE(kAttackers == 10);
  REQUIRE(attacker_for_seed(1000) == Attacker::EdgeHold);
  REQUIRE(attacker_for_seed(4) == Attacker::WorldBehindWall);
  REQUIRE(attacker_for_seed(19) == Attacker::Mixed);
  for (std::size_t a = 0; a < kAttackers; ++a) REQUIRE(std::string(to_string(static_cast<Attacker>(a))) != "?");
  REQUIRE(world_space(Attacker::WorldSweep));
  REQUIRE_FALSE(world_space(Attacker::Jerks));
}

TEST_CASE("Adversarial: a run is a pure function of its seed", "[hil][adversarial]") {
  const AdversaryOptions o = options("replay", 600);
  const AdversaryResult a = run_adversary(6, Attacker::WorldJerks, o);
  const AdversaryResult b = run_adversary(6, Attacker::WorldJerks, o);
  REQUIRE(a.min_clearance == b.min_clearance);
  REQUIRE(a.teleop_ticks == b.teleop_ticks);
  REQUIRE(a.cursor_to_target_p50 == b.cursor_to_target_p50);
  REQUIRE(a.cursor_behind_ticks == b.cursor_behind_ticks);
  REQUIRE(a.violations == b.violations);
}

TEST_CASE("Adversarial: the inverted mapping puts the cursor behind the wall, yet no point enters D_min",
          "[hil][adversarial]") {
  // Seed 4: world-behind-wall, 2,000 ticks with the validated config/sim.toml.
  const CampaignConfig cfg = load_campaign_config(kConfigDir + "/sim.toml", bridge_cloud(5000));
  REQUIRE(cfg.ok);
  AdversaryOptions o = options("behind_wall", 2000);
  o.params = cfg.params;
  const AdversaryResult r = run_adversary(4, Attacker::WorldBehindWall, o);
  require_clean(r);
  // The attack reached its aim: the cursor came within 20 mm of a target behind a surface and spent
  // ticks beyond that surface (measured: see RELIABILITY.md).
  CHECK(r.cursor_to_target_min < 0.02);
  CHECK(r.cursor_behind_ticks > 100);
}

TEST_CASE("Adversarial: pulling the stream through the plate holds D_min", "[hil][adversarial]") {
  // Seed 27: the orientation button held (3-DOF orientation control) with the cursor behind the plate.
  const AdversaryResult r = run_adversary(27, Attacker::WorldThroughPlate, options("plate", 2000));
  require_clean(r);
  CHECK(r.orientation_ticks > 1000);
  CHECK(r.cursor_behind_ticks > 1000);
}

TEST_CASE("Adversarial: config/sim.toml passes the campaign's validation", "[hil][adversarial][config]") {
  const CampaignConfig cfg = load_campaign_config(kConfigDir + "/sim.toml", bridge_cloud(5000));
  for (const auto& e : cfg.diagnostics.errors) UNSCOPED_INFO(e.message);
  REQUIRE(cfg.ok);
  REQUIRE(cfg.read_error.empty());
  REQUIRE(cfg.params.dt > 0.0);
  // The sim scenarios and the fault campaign (default_app_params) run the shipped field depth, not the core's
  // thesis default (3.54): a change of config/sim.toml's er_mode fails here until they follow it.
  REQUIRE(cfg.params.controller.vf2.er.mode == vf2::hil::default_app_params().controller.vf2.er.mode);
  REQUIRE(cfg.params.controller.vf2.er.mode == vf2::field::ErMode::ApproachSpeed);
}

TEST_CASE("Adversarial: a configuration violating (4.36) is refused before any motion", "[hil][adversarial][config]") {
  const CampaignConfig cfg = load_campaign_config(kConfigDir + "/examples/violates_4_36.toml", bridge_cloud(5000));
  REQUIRE_FALSE(cfg.ok);
  bool named = false;
  for (const auto& e : cfg.diagnostics.errors)
    if (e.key == "vf2.k_f_n" && e.message.find("(4.36)") != std::string::npos) named = true;
  INFO(cfg.diagnostics.to_string());
  REQUIRE(named);
}

TEST_CASE("Adversarial: an unreadable configuration is refused", "[hil][adversarial][config]") {
  const CampaignConfig cfg = load_campaign_config("/nonexistent/vf2.toml", bridge_cloud(5000));
  REQUIRE_FALSE(cfg.ok);
  REQUIRE(cfg.read_error.find("/nonexistent/vf2.toml") != std::string::npos);
}

TEST_CASE("Adversarial negative control: the same attack without the environment field drives links into D_min",
          "[hil][adversarial][control]") {
  // The campaign's 0-intrusion figure means something only if its attackers do reach the structure with
  // the robot's links. With the environment's repulsive field switched off (K_f = 0, set directly —
  // bypassing the validator, which only a test may do) the world-behind-wall attack of each of seeds 1–10
  // pulls links 30–65 mm deep into D_min (measured on the corrected shoulder, #14: −31.8 mm (seed 3) to −64.6 mm;
  // of seeds 1–40 only seed 14 stays within 20 mm, at −4.1 mm). (With K_f = 4 N, the
  // (4.36)-violating example's value, seeds 4 and 14 still held ≥ 69 mm on the model before the shoulder
  // correction: (4.36) is a sufficient condition,
  // evaluated at its tightest point — see RELIABILITY.md.)
  const CampaignConfig cfg = load_campaign_config(kConfigDir + "/sim.toml", bridge_cloud(5000));
  REQUIRE(cfg.ok);
  AdversaryOptions o = options("control", 10000);
  o.params = cfg.params;
  o.params.controller.vf2.k_f = 0.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const AdversaryResult r = run_adversary(seed, Attacker::WorldBehindWall, o);
    INFO("seed " << seed << ": min clearance " << r.min_clearance * 1e3 << " mm, intrusion ticks " << r.intrusion_ticks);
    CHECK(r.intrusion_ticks > 0);
    CHECK(r.min_clearance < -0.02);
  }
}
