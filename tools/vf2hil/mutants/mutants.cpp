// vf2hil_mutants: the mutation test of the safety logic. Built ONLY for this test: the supervisor, the
// safety-I/O node, the DENSO link and the Falcon driver compiled again with VF2_MUTANTS, which turns the
// numbered mutation points (VF2_MUTANT(n), vf2/core/mutation.hpp) into live branches, and linked into this
// runner alone — the production libraries compile those points to `false`.
//
// Each mutant is run through the fault campaign (faults_campaign.cpp, the same runs `vf2hil faults`
// makes): seeds 1, 2, … until a run reports a violation (killed) or the seeds are used up (survivor).
// Mutant 0 (none) first: the campaign must be clean without a mutant, or no kill means anything.
// `vf2hil mutants [--quick] [--json]` runs this binary; exit 0 = every mutant killed, 1 = a survivor,
// 2 = usage or a campaign that is not clean without a mutant.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "vf2/hil/faults_campaign.hpp"

namespace vf2 {
int g_active_mutant = 0;
}

namespace {

struct Mutant {
  int id;
  const char* name;
  const char* what;
  const char* equivalent = nullptr;  // why the campaign cannot kill it: the outputs are the same (documented)
};

// Every mutation point of the sources above; the numbers are those of VF2_MUTANT(n).
constexpr Mutant kMutants[] = {
    {1, "estop-reset-while-pressed", "supervisor: EStopLatched honours a reset while the e-stop is still pressed"},
    {2, "estop-latched-drive-on", "supervisor: EStopLatched requests drive power again after the stop"},
    {3, "stop-no-latch", "supervisor: the category-1 stop ends in Ready instead of EStopLatched/Fault (missing latch)"},
    {4, "hold-blast-open", "supervisor: Hold keeps the blast valve open"},
    {5, "stopping-force-on", "supervisor: Stopping keeps the haptic force on"},
    {6, "stopping-blast-on", "supervisor: Stopping keeps the blast valve open while the enable is held"},
    {7, "stop-timeout-doubled", "supervisor: Stopping ignores 'at rest' and waits twice the stop timeout"},
    {8, "robot-error-ignored", "supervisor: a robot controller error does not fault"},
    {9, "link-loss-ignored", "supervisor: the robot link lost does not fault"},
    {10, "heartbeat-loss-ignored", "supervisor: a lost safety-node heartbeat does not stop",
     "the safety-I/O driver also reads a lost heartbeat as e-stop (inputs.estop), so the supervisor stops on estop_ok alone: same outputs, only the reason differs (EStop instead of HeartbeatLost)"},
    {11, "overrun-budget-ignored", "supervisor: the overrun budget exceeded does not stop"},
    {12, "fault-reset-with-robot-error", "supervisor: Fault honours a reset while the robot error is present"},
    {13, "haptic-loss-ignored", "supervisor: a lost haptic device in Teleop does not hold",
     "ControlApp derives the dead-man from the device's health (enable_held = haptic_ok && button): a lost device also releases the enable, and the supervisor holds by that path in the same tick"},
    {14, "deadman-ignored", "supervisor: the dead-man released in Teleop does not hold"},
    {15, "fault-drive-on", "supervisor: Fault keeps drive enable on (gate inverted)"},
    {16, "fault-robot-command", "supervisor: Fault keeps sending robot commands"},
    {17, "fault-reset-link-down", "supervisor: Fault honours a reset while the robot link is down"},
    {18, "stopping-operator-motion", "supervisor: Stopping still lets the operator's cursor drive the robot"},
    {19, "hold-force-on", "supervisor: Hold keeps the haptic force on"},
    {20, "heartbeat-timeout-doubled", "safety-I/O driver: the node heartbeat consumer timeout doubled"},
    {21, "stale-pdo-healthy", "safety-I/O driver: a stale TPDO1 is read as healthy"},
    {22, "bus-off-ignored", "safety-I/O driver: CAN bus-off is not a cause",
     "the bus-off reaches the driver as an error frame, which it latches as a cause of its own (kCauseErrorFrame) in the same poll: the same stop in the same tick"},
    {23, "latch-keeps-blast", "safety-I/O driver: a latched stop does not close the blast valve itself",
     "defence in depth below a correct supervisor: the supervisor closes the valve in the same tick, so the RPDO carries it off either way; it would only show with a broken supervisor as well"},
    {24, "robot-error-frame-ignored", "DENSO driver: a $E controller error is not reported"},
    {25, "silence-timeout-doubled", "DENSO driver: the silence timeout doubled"},
    // Equivalent for the campaign until the falcon-silent kind (a plugged device that sends nothing): an unplug
    // and cut packets are seen sooner by the USB link's connected flag and the read's own error.
    {26, "falcon-lost-timeout-x50", "Falcon driver: the lost-device timeout 50 times longer"},
};

struct Outcome {
  bool killed = false;
  std::uint64_t seed = 0;
  std::string violation;
  std::uint64_t runs = 0;
};

Outcome run_mutant(int id, std::uint64_t seeds, const std::string& out) {
  vf2::g_active_mutant = id;
  vf2::hil::faults::CampaignOptions opt;
  opt.ticks = 3000;
  opt.out_dir = out;
  Outcome o;
  for (std::uint64_t s = 1; s <= seeds && !o.killed; ++s) {
    ++o.runs;
    vf2::hil::faults::RunResult r;
    try {
      r = vf2::hil::faults::run_campaign(s, opt);
    } catch (const std::exception& e) {
      r.violations.push_back(std::string("the run threw: ") + e.what());
    }
    if (!r.violations.empty()) {
      o.killed = true;
      o.seed = s;
      o.violation = r.violations.front();
    }
  }
  vf2::g_active_mutant = 0;
  return o;
}

std::string json_escape(const std::string& in) {
  std::string out;
  for (char c : in) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, json = false;
  std::string out = "hil-out/mutants";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    else if (std::strcmp(argv[i], "--json") == 0) json = true;
    else if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
    else {
      std::fprintf(stderr, "vf2hil mutants: unknown argument '%s' (usage: [--quick] [--json] [--out DIR])\n", argv[i]);
      return 2;
    }
  }
  // Seeds per mutant: a mutant is killed by its first violating run; a survivor costs all of them.
  const std::uint64_t seeds = quick ? 25 : 100;
  std::filesystem::create_directories(out);
  const auto wall0 = std::chrono::steady_clock::now();
  const Outcome base = run_mutant(0, seeds, out);
  if (base.killed) {
    std::fprintf(stderr, "vf2hil mutants: the campaign is not clean WITHOUT a mutant (seed %llu: %s): no kill would mean anything\n",
                 static_cast<unsigned long long>(base.seed), base.violation.c_str());
    return 2;
  }
  std::vector<Outcome> res;
  std::size_t killed = 0;
  for (const Mutant& m : kMutants) {
    res.push_back(run_mutant(m.id, seeds, out));
    if (res.back().killed) ++killed;
    if (!json)
      std::fprintf(stderr, "mutant %2d %-30s %s\n", m.id, m.name,
                   res.back().killed ? ("killed by seed " + std::to_string(res.back().seed)).c_str() : "SURVIVED");
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const std::size_t n = std::size(kMutants);
  if (json) {
    std::printf("{\"mutants\": %zu, \"killed\": %zu, \"survivors\": [", n, killed);
    bool first = true;
    for (std::size_t i = 0; i < n; ++i)
      if (!res[i].killed) {
        std::printf("%s\"%s\"", first ? "" : ", ", kMutants[i].name);
        first = false;
      }
    std::printf("], \"equivalent\": [");
    first = true;
    for (std::size_t i = 0; i < n; ++i)
      if (!res[i].killed && kMutants[i].equivalent != nullptr) {
        std::printf("%s\"%s\"", first ? "" : ", ", kMutants[i].name);
        first = false;
      }
    std::printf("], \"seeds_per_mutant\": %llu, \"baseline_runs_clean\": %llu, \"details\": [",
                static_cast<unsigned long long>(seeds), static_cast<unsigned long long>(base.runs));
    for (std::size_t i = 0; i < n; ++i)
      std::printf("%s\n  {\"id\": %d, \"name\": \"%s\", \"what\": \"%s\", \"killed\": %s, \"seed\": %llu, \"runs\": %llu, \"violation\": \"%s\"}",
                  i ? "," : "", kMutants[i].id, kMutants[i].name, json_escape(kMutants[i].what).c_str(),
                  res[i].killed ? "true" : "false", static_cast<unsigned long long>(res[i].seed),
                  static_cast<unsigned long long>(res[i].runs), json_escape(res[i].violation).c_str());
    std::printf("]}\n");
  } else {
    std::printf("vf2hil mutants: %zu mutants, %zu killed, %zu survived (score %.1f %%), %llu seeds per mutant, "
                "campaign clean without a mutant (%llu runs); %.0f s wall\n\n",
                n, killed, n - killed, 100.0 * static_cast<double>(killed) / static_cast<double>(n),
                static_cast<unsigned long long>(seeds), static_cast<unsigned long long>(base.runs), wall);
    std::printf("id  mutant                          killed by         first violation\n");
    for (std::size_t i = 0; i < n; ++i) {
      char kb[32];
      if (res[i].killed) std::snprintf(kb, sizeof kb, "seed %llu", static_cast<unsigned long long>(res[i].seed));
      else std::snprintf(kb, sizeof kb, "SURVIVED (%llu)", static_cast<unsigned long long>(res[i].runs));
      std::printf("%2d  %-30s  %-16s  %s\n    %s\n", kMutants[i].id, kMutants[i].name, kb, res[i].violation.c_str(),
                  kMutants[i].what);
      if (!res[i].killed && kMutants[i].equivalent != nullptr) std::printf("    equivalent: %s\n", kMutants[i].equivalent);
      else if (!res[i].killed) std::printf("    NOT EQUIVALENT: a hole in the campaign\n");
    }
  }
  // Every survivor must be a documented equivalent mutant; anything else is a hole in the campaign.
  for (std::size_t i = 0; i < n; ++i)
    if (!res[i].killed && kMutants[i].equivalent == nullptr) return 1;
  return 0;
}
