// vf2hil adversarial: simulated operators that try to break through the structure with the default
// (valid) configuration — the grip held at the workspace edges (the mapping drifts the cursor through
// walls and into beams), fast jerks across the workspace, fast full-range shaking, and the orientation
// button held while sweeping (pulling the stream through the plate). Every invariant of `vf2hil faults`
// is checked every tick; the pass criterion is 0 intrusions into D_min (and 0 other violations).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include "faults_common.hpp"
#include "hil_commands.hpp"

namespace vf2hil {
namespace {

using namespace faults;
using namespace vf2;

enum class Tactic : std::uint8_t { EdgeHold, Jerks, Shake, StreamThroughPlate, kCount };
const char* to_string(Tactic t) {
  switch (t) {
    case Tactic::EdgeHold: return "edge-hold";
    case Tactic::Jerks: return "jerks";
    case Tactic::Shake: return "shake";
    case Tactic::StreamThroughPlate: return "stream-through-plate";
    case Tactic::kCount: break;
  }
  return "?";
}

struct AdvResult {
  double min_clearance = 1e9;
  std::uint64_t intrusion_ticks = 0;
  std::vector<std::string> violations;
  std::array<std::uint64_t, 4> tactic_ticks{};
  std::uint64_t teleop_ticks = 0;
};

AdvResult run_adversary(std::uint64_t seed, std::uint64_t ticks, std::size_t points, const std::string& out) {
  AdvResult res;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Sim sim((std::filesystem::path(out) / "run").string(), seed, points);
  InvariantChecker check(sim);
  if (!sim.to_teleop([&] { check.check(true, true); })) check.violations.push_back("did not reach Teleop");
  // A random point of (a box slightly larger than) the Falcon's workspace; the mock refuses the
  // unreachable ones and the grip stops at its end stop, as a real one does.
  auto random_point = [&] { return Vec3(0.055 * u(rng), 0.055 * u(rng), 0.01 + 0.05 * u(rng)); };
  Tactic tactic = Tactic::EdgeHold;
  std::uint64_t segment_end = 0, next_jerk = 0;
  Vec3 hold = Vec3::Zero();
  double freq = 5.0;
  std::uint8_t buttons = 0x1;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    mocks::MockFalcon& f = sim.w->board->falcon_mock();
    if (k >= segment_end) {
      tactic = static_cast<Tactic>(std::uniform_int_distribution<int>(0, 3)(rng));
      segment_end = k + std::uniform_int_distribution<std::uint64_t>(100, 800)(rng);
      hold = random_point();
      // Edge hold: push one axis to its end stop.
      if (tactic == Tactic::EdgeHold) hold[std::uniform_int_distribution<int>(0, 2)(rng)] = 0.08 * (u(rng) > 0 ? 1 : -1);
      freq = 2.0 + 6.0 * (u(rng) + 1.0);
      buttons = tactic == Tactic::StreamThroughPlate ? 0x3 : 0x1;
    }
    const double t = static_cast<double>(k) * 1e-3;
    switch (tactic) {
      case Tactic::EdgeHold:
        if (!f.set_grip_position(hold)) {
          // Beyond the end stop: walk toward it until the mechanism refuses.
          const Vec3 step = f.grip_position() + 0.0005 * (hold - f.grip_position()).normalized();
          (void)f.set_grip_position(step);
        }
        break;
      case Tactic::Jerks:
        if (k >= next_jerk) {
          (void)f.set_grip_position(random_point());
          next_jerk = k + std::uniform_int_distribution<std::uint64_t>(5, 50)(rng);
        }
        break;
      case Tactic::Shake:
        (void)f.set_grip_position(Vec3(0.04 * std::sin(2 * kPi * freq * t), 0.04 * std::cos(2 * kPi * freq * t),
                                       0.01 + 0.035 * std::sin(2 * kPi * 0.7 * freq * t)));
        break;
      case Tactic::StreamThroughPlate:
        // Orientation control held while the grip sweeps toward (and the stream through) the structure.
        (void)f.set_grip_position(hold + Vec3(0.02 * std::sin(2 * kPi * 0.5 * t), 0.0, 0.02 * std::cos(2 * kPi * 0.5 * t)));
        break;
      case Tactic::kCount: break;
    }
    f.set_buttons(buttons);
    bool reset = false, resume = false;
    if (k % 250 == 125) {  // the operator insists: recover and carry on
      const SafetyState s = sim.state();
      if (s == SafetyState::EStopLatched || s == SafetyState::Fault || s == SafetyState::Hold) {
        sim.w->app->request(runtime::Request::Reset);
        reset = true;
      } else if (s == SafetyState::Ready) {
        sim.w->app->request(runtime::Request::Teleop);
        resume = true;
      }
    }
    sim.tick();
    check.check(reset, resume);
    ++res.tactic_ticks[static_cast<std::size_t>(tactic)];
    if (sim.state() == SafetyState::Teleop) ++res.teleop_ticks;
  }
  boards::ScenarioSummary s;
  sim.w->finish(s);
  res.intrusion_ticks = sim.w->app->stats().intrusion_ticks;
  res.min_clearance = check.min_clearance;
  res.violations = std::move(check.violations);
  if (s.telemetry_dropped != 0) res.violations.push_back(std::to_string(s.telemetry_dropped) + " telemetry records dropped");
  return res;
}

int run_adversarial(std::uint64_t runs, std::uint64_t seed, const std::string& out, std::uint64_t ticks, std::size_t points) {
  std::filesystem::create_directories(out);
  Distribution clearance;
  std::uint64_t intrusions = 0, teleop = 0, total = 0;
  std::array<std::uint64_t, 4> tactic{};
  std::vector<std::string> violations;
  for (std::uint64_t i = 0; i < runs; ++i) {
    AdvResult r;
    try {
      r = run_adversary(seed + i, ticks, points, out);
    } catch (const std::exception& e) {
      r.violations.push_back(std::string("the run threw: ") + e.what());
    }
    intrusions += r.intrusion_ticks;
    teleop += r.teleop_ticks;
    for (std::size_t t = 0; t < 4; ++t) { tactic[t] += r.tactic_ticks[t]; total += r.tactic_ticks[t]; }
    if (r.min_clearance < 1e8) clearance.add(r.min_clearance);
    for (const auto& v : r.violations) violations.push_back("seed " + std::to_string(seed + i) + ": " + v);
    if ((i + 1) % 50 == 0) std::fprintf(stderr, "vf2hil adversarial: %llu/%llu runs\n", static_cast<unsigned long long>(i + 1),
                                        static_cast<unsigned long long>(runs));
  }
  std::ostringstream rep;
  rep << "vf2hil adversarial: " << runs << " runs, seeds " << seed << "…" << seed + runs - 1 << ", " << ticks
      << " ticks each, default (valid) configuration, " << points << "-point bridge scene\n";
  rep << "ticks by tactic:";
  for (std::size_t t = 0; t < 4; ++t) rep << " " << to_string(static_cast<Tactic>(t)) << "=" << tactic[t];
  rep << "\nticks in Teleop: " << teleop << " of " << total << "\n";
  rep << "intrusions into D_min (ticks): " << intrusions << "\n";
  rep << "minimum capsule clearance per run (mm): min " << clearance.pct(0) * 1e3 << ", p1 " << clearance.pct(1) * 1e3
      << ", p50 " << clearance.pct(50) * 1e3 << ", max " << clearance.pct(100) * 1e3 << "\n";
  rep << "(a configuration violating (4.36) is refused by the validator before any motion: core/config, another helper's part)\n";
  for (std::size_t i = 0; i < violations.size() && i < 50; ++i) rep << "VIOLATION " << violations[i] << "\n";
  rep << "violations: " << violations.size() << "\n";
  std::printf("%s", rep.str().c_str());
  std::ofstream(std::filesystem::path(out) / "adversarial-report.txt") << rep.str();
  return violations.empty() && intrusions == 0 ? 0 : 1;
}

const Registrar adversarial_registrar([](CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("adversarial", "simulated operators trying to break through the structure (0 intrusions)");
  auto runs = std::make_shared<std::uint64_t>(1000);
  auto seed = std::make_shared<std::uint64_t>(1);
  auto out = std::make_shared<std::string>("hil-out/adversarial");
  auto ticks = std::make_shared<std::uint64_t>(3000);
  auto points = std::make_shared<std::size_t>(5000);
  cmd->add_option("--runs", *runs, "number of runs");
  cmd->add_option("--seed", *seed, "first seed");
  cmd->add_option("--out", *out, "output directory");
  cmd->add_option("--ticks", *ticks, "ticks per run after reaching Teleop");
  cmd->add_option("--points", *points, "points of the bridge scene");
  cmd->callback([=, &exit_code] {
    if (*runs == 0 || *ticks == 0 || *points < 100) {
      std::fprintf(stderr, "vf2hil adversarial: --runs, --ticks ≥ 1 and --points ≥ 100\n");
      exit_code = 2;
      return;
    }
    exit_code = run_adversarial(*runs, *seed, *out, *ticks, *points);
  });
});

}  // namespace
}  // namespace vf2hil
