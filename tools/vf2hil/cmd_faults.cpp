// vf2hil faults: the fault-injection campaign (seeded lockstep runs, every invariant checked every tick).
// The report: faults injected by kind, detections, reaction times (max and distribution), the violations
// with the seed that replays each, and the last line `violations: N`. Exit 1 when N > 0.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "vf2/hil/faults_campaign.hpp"
#include "hil_commands.hpp"

namespace vf2hil {
namespace {

using namespace vf2::hil::faults;

int run_faults(std::uint64_t runs, std::uint64_t seed, const std::string& out, std::uint64_t ticks, bool restricted_panel,
               bool interlock) {
  CampaignOptions opt;
  opt.ticks = ticks;
  opt.out_dir = out;
  opt.restricted_panel = restricted_panel;
  opt.interlock = interlock;
  double restricted_min = 1e9;  // invariant 5: the closest stream with the valve open on its wire
  std::filesystem::create_directories(out);
  std::array<KindFigures, kFaultKinds> total{};
  std::vector<std::string> violations, excused;
  Distribution clearance;
  double self_min = 1e9, platform_min = 1e9;
  std::uint64_t self_ticks = 0, platform_ticks = 0;
  std::string self_seeds, platform_seeds;
  std::uint64_t sim_ticks = 0, overruns = 0, records = 0, dropped = 0, flashes = 0;
  std::map<std::string, std::uint64_t> final_states;
  const auto wall0 = std::chrono::steady_clock::now();
  for (std::uint64_t i = 0; i < runs; ++i) {
    const std::uint64_t s = seed + i;
    opt.config_flash = s % 10 == 0;  // one run in ten flashes and rolls back a configuration while idle
    RunResult r;
    try {
      r = run_campaign(s, opt);
    } catch (const std::exception& e) {
      r.violations.push_back(std::string("the run threw: ") + e.what());
    }
    for (std::size_t k = 0; k < kFaultKinds; ++k) {
      KindFigures& t = total[k];
      const KindFigures& f = r.kinds[k];
      t.injected += f.injected;
      t.must_gate += f.must_gate;
      t.detected += f.detected;
      t.gated += f.gated;
      t.bound_ticks = std::max(t.bound_ticks, f.bound_ticks);
      t.reaction.insert(t.reaction.end(), f.reaction.begin(), f.reaction.end());
      for (std::size_t o = 0; o < kWireOutputs; ++o) {
        t.wire_ms[o].insert(t.wire_ms[o].end(), f.wire_ms[o].begin(), f.wire_ms[o].end());
        t.wire_already_off[o] += f.wire_already_off[o];
        t.wire_not_seen[o] += f.wire_not_seen[o];
      }
    }
    for (const auto& v : r.violations) violations.push_back("seed " + std::to_string(s) + ": " + v);
    for (const auto& e : r.excused) excused.push_back("seed " + std::to_string(s) + ": " + e);
    if (r.min_clearance < 1e8) clearance.add(r.min_clearance);
    restricted_min = std::min(restricted_min, r.min_restricted_valve_open);
    self_min = std::min(self_min, r.min_self_clearance);
    platform_min = std::min(platform_min, r.min_platform_clearance);
    self_ticks += r.self_intrusion_ticks;
    platform_ticks += r.platform_intrusion_ticks;
    if (r.self_intrusion_ticks > 0) self_seeds += " " + std::to_string(s);
    if (r.platform_intrusion_ticks > 0) platform_seeds += " " + std::to_string(s);
    sim_ticks += r.ticks;
    overruns += r.overruns;
    records += r.telemetry_records;
    dropped += r.telemetry_dropped;
    flashes += r.config_flash_done ? 1 : 0;
    ++final_states[r.final_state];
    if ((i + 1) % 50 == 0) std::fprintf(stderr, "vf2hil faults: %llu/%llu runs, %zu violation(s)\n",
                                        static_cast<unsigned long long>(i + 1), static_cast<unsigned long long>(runs), violations.size());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  std::ostringstream rep;
  rep << "vf2hil faults: " << runs << " runs, seeds " << seed << "…" << seed + runs - 1 << ", " << ticks
      << " fault-phase ticks each (after reaching Teleop), " << sim_ticks << " ticks simulated in " << wall << " s\n\n";
  rep << "kind                   injected  must-gate  gated  detected  bound  reaction ticks: p50   p99   max\n";
  std::uint64_t all = 0;
  for (std::size_t k = 0; k < kFaultKinds; ++k) {
    KindFigures& t = total[k];
    all += t.injected;
    Distribution d;
    d.v = t.reaction;
    // No gated fault of this kind: no reaction measured — "n/a", never 0 ticks.
    char reaction[64] = "                n/a";
    if (!d.v.empty()) std::snprintf(reaction, sizeof reaction, "%19.0f %5.0f %5.0f", d.pct(50), d.pct(99), d.pct(100));
    char line[256];
    std::snprintf(line, sizeof line, "%-22s %8llu  %9llu  %5llu  %8llu  %5llu  %s\n",
                  to_string(static_cast<FaultKind>(k)), static_cast<unsigned long long>(t.injected),
                  static_cast<unsigned long long>(t.must_gate), static_cast<unsigned long long>(t.gated),
                  static_cast<unsigned long long>(t.detected), static_cast<unsigned long long>(t.bound_ticks), reaction);
    rep << line;
  }
  rep << "(reaction ticks: injection → the supervisor's gate, inside the controller; the bound is the fixed\n"
         " table's, RELIABILITY.md \"Bounds\")\n";
  rep << "total injected: " << all << "\n\n";
  // On the wires, in the mocks' clock: each must-gate fault's reference on its wire → each output off
  // on its own wire. "n/a" = nothing measured (the output was already off, or never seen off).
  rep << "wire to wire (ms, mock clock; p50 / max over the gated faults; already off / not seen):\n";
  rep << "kind              reference                          blast valve off      drive enable off     robot hold ($H)      zero force\n";
  const std::map<FaultKind, const char*> refs{{FaultKind::EStopPress, "press frame (TPDO1) on the bus"},
                                              {FaultKind::HeartbeatLoss, "last heartbeat on the bus"},
                                              {FaultKind::DensoSilence, "serial line quiet from"},
                                              {FaultKind::DensoDisconnect, "serial cable pulled"},
                                              {FaultKind::FalconUnplug, "USB cable pulled"},
                                              {FaultKind::DeadmanRelease, "first packet, button released"},
                                              {FaultKind::OverrunBurst, "overruns reported (no wire)"}};
  for (const auto& [kind, ref] : refs) {
    KindFigures& t = total[static_cast<std::size_t>(kind)];
    char head[96];
    std::snprintf(head, sizeof head, "%-17s %-34s", to_string(kind), ref);
    rep << head;
    for (std::size_t o = 0; o < kWireOutputs; ++o) {
      Distribution d;
      d.v = t.wire_ms[o];
      char cell[64];
      if (d.v.empty()) std::snprintf(cell, sizeof cell, " n/a (%llu/%llu)", static_cast<unsigned long long>(t.wire_already_off[o]),
                                     static_cast<unsigned long long>(t.wire_not_seen[o]));
      else std::snprintf(cell, sizeof cell, " %.1f / %.1f (%llu/%llu)", d.pct(50), d.pct(100),
                         static_cast<unsigned long long>(t.wire_already_off[o]), static_cast<unsigned long long>(t.wire_not_seen[o]));
      char padded[64];
      std::snprintf(padded, sizeof padded, "%-21s", cell);
      rep << padded;
    }
    rep << "\n";
  }
  rep << "\nreaction-time distribution (ticks, all must-gate faults, inside the controller):\n";
  Distribution all_r;
  for (const auto& t : total) all_r.v.insert(all_r.v.end(), t.reaction.begin(), t.reaction.end());
  std::map<std::string, std::uint64_t> buckets;
  const std::array<std::pair<double, const char*>, 7> edges{{{0, "0"}, {1, "1"}, {2, "2"}, {5, "3-5"}, {20, "6-20"}, {50, "21-50"}, {1e18, ">50"}}};
  std::array<std::uint64_t, 7> counts{};
  for (double r : all_r.v)
    for (std::size_t e = 0; e < edges.size(); ++e)
      if (r <= edges[e].first) { ++counts[e]; break; }
  for (std::size_t e = 0; e < edges.size(); ++e) rep << "  " << edges[e].second << ": " << counts[e] << "\n";
  if (all_r.v.empty()) rep << "  max: n/a (no must-gate fault was gated)\n\n";
  else rep << "  max: " << all_r.pct(100) << "\n\n";
  if (clearance.v.empty()) rep << "minimum clearance per run (m): n/a (no obstacle point in range in any run)\n";
  else rep << "minimum clearance per run (m): min " << clearance.pct(0) << ", p1 " << clearance.pct(1) << ", p50 "
           << clearance.pct(50) << " (" << clearance.v.size() << " of " << runs << " runs had an obstacle in range)\n";
  // Self and platform: reported, not (yet) violations (faults_common.cpp); "n/a" when nothing was measured.
  const auto mm = [](double m) { return m < 1e8 ? std::to_string(m * 1e3) + " mm" : std::string("n/a (nothing measured)"); };
  rep << "self-collision pairs: minimum clearance " << mm(self_min) << ", " << self_ticks << " tick(s) inside D_min"
      << (self_seeds.empty() ? "" : " (seeds" + self_seeds + ")") << " — reported, not a violation yet\n";
  rep << "platform: minimum clearance " << mm(platform_min) << ", " << platform_ticks << " tick(s) inside D_min"
      << (platform_seeds.empty() ? "" : " (seeds" + platform_seeds + ")") << " — reported, not a violation yet\n";
  if (restricted_panel)
    rep << "restricted panel under the deck (invariant 5" << (interlock ? "" : ", the interlock OFF: negative control")
        << "): closest stream with the valve open on its wire "
        << (restricted_min < 1e8 ? std::to_string(restricted_min * 1e3) + " mm" : std::string("n/a (the valve never opened)")) << "\n";
  rep << "overruns (clock stalls, counted by the runner): " << overruns << "\n";
  rep << "telemetry: " << records << " records for " << sim_ticks << " ticks, dropped " << dropped << "\n";
  rep << "configuration flash + rollback while idle: " << flashes << " runs\n";
  rep << "final states:";
  for (const auto& [st, c] : final_states) rep << " " << st << "=" << c;
  rep << "\n\n";
  // Every must-gate fault not counted as gated, and every gate on leaving a power-up state, with its reason
  // (faults_campaign.cpp): the difference between "must-gate" and "gated" above, accounted for.
  rep << "must-gate faults not counted as gated, or gated only on leaving a power-up state: " << excused.size() << "\n";
  for (const auto& e : excused) rep << "  " << e << "\n";
  rep << "\n";
  for (std::size_t i = 0; i < violations.size() && i < 50; ++i) rep << "VIOLATION " << violations[i] << "\n";
  if (violations.size() > 50) rep << "… " << violations.size() - 50 << " more\n";
  rep << "violations: " << violations.size() << "\n";
  std::printf("%s", rep.str().c_str());
  std::ofstream(std::filesystem::path(out) / "faults-report.txt") << rep.str();
  return violations.empty() ? 0 : 1;
}

const Registrar faults_registrar([](CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("faults", "fault-injection campaign: randomised seeded lockstep runs, invariants every tick");
  auto runs = std::make_shared<std::uint64_t>(1000);
  auto seed = std::make_shared<std::uint64_t>(1);
  auto out = std::make_shared<std::string>("hil-out/faults");
  auto ticks = std::make_shared<std::uint64_t>(3000);
  auto quick = std::make_shared<bool>(false);
  auto restricted = std::make_shared<bool>(false);
  auto no_interlock = std::make_shared<bool>(false);
  cmd->add_option("--runs", *runs, "number of runs (seeds S, S+1, …)");
  cmd->add_flag("--restricted-panel", *restricted,
                "a plywood panel under the deck where the stream goes: invariant 5 exercised (issue 20)");
  cmd->add_flag("--no-interlock", *no_interlock, "the blast-valve interlock off (invariant 5's negative control)");
  cmd->add_option("--seed", *seed, "first seed");
  cmd->add_option("--out", *out, "output directory (faults-report.txt, scratch run folder)");
  cmd->add_option("--ticks", *ticks, "fault-phase ticks per run (1 ms each), ≥ 600");
  cmd->add_flag("--quick", *quick, "the CI-sized campaign: 50 runs");
  cmd->callback([=, &exit_code] {
    if (*runs == 0 || *ticks < 600) {
      std::fprintf(stderr, "vf2hil faults: --runs must be ≥ 1 and --ticks ≥ 600\n");
      exit_code = 2;
      return;
    }
    exit_code = run_faults(*quick ? 50 : *runs, *seed, *out, *ticks, *restricted, !*no_interlock);
  });
});

}  // namespace
}  // namespace vf2hil
