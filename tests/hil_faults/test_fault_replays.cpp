// The fault-injection campaign as a specification: a run is a pure function of its seed; each kind of
// fault that must stop the outputs does so within its bound (RELIABILITY.md, "bounds"); and the seeds
// that found violations replay clean after their fixes.
#include <catch2/catch.hpp>

#include <filesystem>

#include "vf2/testing/scratch_path.hpp"
#include "vf2/hil/faults_campaign.hpp"

using namespace vf2::hil::faults;

namespace {
CampaignOptions options(const std::string& name, std::uint64_t ticks = 1500) {
  CampaignOptions o;
  o.ticks = ticks;
  o.out_dir = vf2::testing::scratch_path("vf2_hil_faults_" + name);
  return o;
}
void require_clean(const RunResult& r) {
  std::string all;  // every violation in the failure's message (UNSCOPED_INFO would go to the first REQUIRE)
  for (const auto& v : r.violations) all += v + "\n";
  INFO(all);
  REQUIRE(r.reached_teleop);
  REQUIRE(r.violations.empty());
  REQUIRE(r.telemetry_dropped == 0);
  REQUIRE(r.telemetry_records == r.ticks);
}
}  // namespace

TEST_CASE("Campaign: a run is a pure function of its seed", "[hil][faults]") {
  const CampaignOptions o = options("replay");
  const RunResult a = run_campaign(7, o);
  const RunResult b = run_campaign(7, o);
  REQUIRE(a.ticks == b.ticks);
  REQUIRE(a.violations == b.violations);
  REQUIRE(a.final_state == b.final_state);
  REQUIRE(a.min_clearance == b.min_clearance);
  for (std::size_t k = 0; k < kFaultKinds; ++k) {
    REQUIRE(a.kinds[k].injected == b.kinds[k].injected);
    REQUIRE(a.kinds[k].reaction == b.kinds[k].reaction);
  }
}

TEST_CASE("Campaign: safety-node faults stop the outputs within their bounds", "[hil][faults]") {
  CampaignOptions o = options("safety");
  o.kinds = {FaultKind::EStopPress, FaultKind::CanBusOff, FaultKind::HeartbeatLoss, FaultKind::StalePdo,
             FaultKind::NodeDisconnect, FaultKind::CanErrorFrame, FaultKind::OverrunBurst};
  std::uint64_t gated = 0;
  for (std::uint64_t seed = 100; seed < 104; ++seed) {
    const RunResult r = run_campaign(seed, o);
    require_clean(r);
    for (const auto& k : r.kinds) gated += k.gated;
  }
  REQUIRE(gated > 0);
}

TEST_CASE("Campaign: robot-link and Falcon faults gate or stay harmless", "[hil][faults]") {
  CampaignOptions o = options("devices");
  o.kinds = {FaultKind::DensoSilence, FaultKind::DensoDisconnect, FaultKind::DensoRobotError, FaultKind::DensoGarbage,
             FaultKind::DensoCorruptReplies, FaultKind::FalconUnplug, FaultKind::FalconGarbage,
             FaultKind::FalconNonFinite, FaultKind::FalconJump, FaultKind::FalconShortPackets};
  for (std::uint64_t seed = 200; seed < 204; ++seed) require_clean(run_campaign(seed, o));
}

TEST_CASE("Campaign: clock stalls, map swap and a configuration flash + rollback", "[hil][faults]") {
  CampaignOptions o = options("misc");
  o.kinds = {FaultKind::ClockStall, FaultKind::MapSwap, FaultKind::DeadmanRelease};
  o.config_flash = true;
  const RunResult r = run_campaign(300, o);
  require_clean(r);
  REQUIRE(r.config_flash_done);
  REQUIRE(r.config_flash_ok);
}

// Regression replay. Seed 35 of the quick campaign: a node disconnect, then five corrupted DENSO replies
// around a robot error — the error flag rides on the corrupted $S frames, so it cannot be seen until the
// first intact exchange (124 ticks after the injection). The campaign's fixed 15-tick bound reported a
// violation; the bound now restarts with every disturbed reply (one minimum cycle + one exchange). The
// replay must be clean and the robot error must still end in Fault (gated) — not pass unnoticed.
TEST_CASE("Regression seed 35: robot error hidden by corrupted replies is gated on the first intact $S", "[hil][faults][regression]") {
  const RunResult r = run_campaign(35, options("seed35", 3000));
  require_clean(r);
  const KindFigures& e = r.kinds[static_cast<std::size_t>(FaultKind::DensoRobotError)];
  REQUIRE(e.injected == 1);
  REQUIRE(e.gated == 1);
  REQUIRE(e.reaction.size() == 1);
  REQUIRE(e.reaction[0] > 15.0);  // longer than the undisturbed bound: the corrupted replies delayed it
  REQUIRE(r.kinds[static_cast<std::size_t>(FaultKind::DensoCorruptReplies)].injected == 1);
}

// Regression replays. Seeds 265 and 560 of the 1,000-run campaign: a robot error raised while the line
// held the $E back — replies delayed by the robot controller (265), the controller silent (560). Like
// seed 35 these were the campaign's bound, not the controller: the error cannot be seen before it crosses
// the wire. The bound now starts when the line is free again; both must replay clean, the error gated.
TEST_CASE("Regression seeds 265, 560: robot error behind delayed replies / silence is gated once the line is free",
          "[hil][faults][regression]") {
  for (std::uint64_t seed : {265u, 560u}) {
    INFO("seed " << seed);
    const RunResult r = run_campaign(seed, options("seed" + std::to_string(seed), 3000));
    require_clean(r);
    const KindFigures& e = r.kinds[static_cast<std::size_t>(FaultKind::DensoRobotError)];
    REQUIRE(e.injected >= 1);
    REQUIRE(e.gated == e.must_gate);
  }
}

// Seeds 315, 502, 904 of the 1,000-run campaign (session 4): two robot errors overlapping. The robot
// controller (and its mock) has ONE error state, so the first error's clear ended the second as well; the
// controller then saw intact $S frames without the error flag and honoured the reset — correctly — while the
// campaign still counted the second error present ("not gated within 15 ticks", "Teleop entered while its
// cause lasts"). The campaign now clears the controller's error once, after the last overlapping error; the
// second error then outlasts the first fault's resets, which the supervisor must refuse (it does: it keeps the
// error state of every $S). Each failed before the fix with the violations quoted in RELIABILITY.md.
TEST_CASE("Regression seeds 315, 502, 904: a robot error outlasting another's clear keeps the Fault until it clears",
          "[hil][faults][regression]") {
  for (std::uint64_t seed : {315u, 502u, 904u}) {
    INFO("seed " << seed);
    const RunResult r = run_campaign(seed, options("seed" + std::to_string(seed), 3000));
    require_clean(r);
    const KindFigures& e = r.kinds[static_cast<std::size_t>(FaultKind::DensoRobotError)];
    REQUIRE(e.injected == 2);
    REQUIRE(e.must_gate == 2);
    REQUIRE(e.gated == 2);
  }
}

// Seed 587: a DENSO silence began while the supervisor held (a Falcon fault); 193 ticks in, the operator's
// reset took Hold to Homing — every output off, so the campaign marked the silence "gated" — and Homing went
// to Ready by itself (homed, the link not yet timed out), which the campaign read as "the gate released
// without the operator's recovery". The controller was right: the silence Faulted at 256 ticks, inside its
// bound of 301. Boot / Configured / Homing hold nothing for a cause, so they no longer count as gating a fault.
TEST_CASE("Regression seed 587: a power-up state with its outputs off does not count as gating a fault",
          "[hil][faults][regression]") {
  const RunResult r = run_campaign(587, options("seed587", 3000));
  require_clean(r);
  const KindFigures& s = r.kinds[static_cast<std::size_t>(FaultKind::DensoSilence)];
  REQUIRE(s.injected == 1);
  REQUIRE(s.must_gate == 1);
  REQUIRE(s.gated == 1);
  REQUIRE(s.reaction.size() == 1);
  REQUIRE(s.reaction[0] == 255.0);  // the silence Fault of the supervisor, 256 ticks after the line went quiet
}

// Seed 3 (issue 16): a Falcon unplugged in Ready sends the supervisor to Configured (a power-up state: every output
// off) until the device is back and homed again (tick 3,696). The campaign counted that wait (2,020 ticks) as the fault's
// reaction (falcon-unplug "max 2,020 ticks against its bound 4" in the 1,000-run reports, without a violation). It
// is not a reaction: the fault is "parked" (its outputs checked off every tick there), listed with its reason, and
// kept out of the reaction figures, which stay within the bound.
TEST_CASE("Regression seed 3: a fault parked in a power-up state is listed with its reason, not counted as a reaction",
          "[hil][faults][regression]") {
  const RunResult r = run_campaign(3, options("seed3", 3000));
  std::string all;
  for (const auto& v : r.violations) all += v + "\n";
  for (const auto& e : r.excused) all += "excused: " + e + "\n";
  INFO(all);
  REQUIRE(r.violations.empty());
  const KindFigures& u = r.kinds[static_cast<std::size_t>(FaultKind::FalconUnplug)];
  REQUIRE(u.must_gate >= 1);
  for (const double t : u.reaction) CHECK(t <= static_cast<double>(u.bound_ticks));
  bool parked = false;
  for (const auto& e : r.excused)
    if (e.find("falcon-unplug") != std::string::npos && e.find("parked in a power-up state") != std::string::npos) parked = true;
  CHECK(parked);
}

// The falcon-silent kind (issue 16): a device that stays plugged and enumerated but answers nothing is seen only
// by the driver's lost-device timeout; in Teleop it must hold within lost_timeout + 2 ticks (the kind that kills
// the mutant falcon-lost-timeout-x50).
TEST_CASE("Campaign: a Falcon plugged but silent holds within its bound", "[hil][faults]") {
  CampaignOptions o = options("falcon_silent", 2000);
  o.kinds = {FaultKind::FalconSilent};
  std::uint64_t must = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    INFO("seed " << seed);
    const RunResult r = run_campaign(seed, o);
    require_clean(r);
    const KindFigures& k = r.kinds[static_cast<std::size_t>(FaultKind::FalconSilent)];
    REQUIRE(k.injected >= 1);
    REQUIRE(k.gated == k.must_gate);
    REQUIRE(k.bound_ticks <= 4);
    for (double t : k.reaction) REQUIRE(t <= 4.0);
    must += k.must_gate;
  }
  REQUIRE(must >= 1);
}
