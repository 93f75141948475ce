// vf2hil adversarial: simulated operators that try to break through the structure (faults_adversary.hpp:
// device-space attackers, and world-space attackers aiming at points of the map behind walls, inside the
// I-beam and behind the plate, through the inverted workspace mapping). The configuration is validated
// first, exactly as `vf2ctl validate` and the daemon do (load_config with the rules of validate.hpp, among
// them the no-penetration constraint (4.36), plus the rules against the campaign's map); a refused
// configuration ends the command before any world is built — nothing moves — with exit code 3.
// Every invariant of `vf2hil faults` is checked every tick; the pass criterion is 0 intrusions into D_min
// and 0 other violations. Reports the minimum capsule clearance per run, per attacker.
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "vf2/hil/faults_adversary.hpp"
#include "vf2/hil/faults_config.hpp"
#include "hil_commands.hpp"

namespace vf2hil {
namespace {

using namespace vf2::hil::faults;

// Per-run minimum clearance histogram, mm: (−∞,0) is an intrusion.
constexpr std::array<double, 8> kBinEdgesMm{0, 10, 25, 50, 75, 100, 150, 200};

struct KindFigures {
  std::uint64_t runs = 0, intrusion_ticks = 0, violations = 0, teleop = 0, ticks = 0, orientation = 0, behind = 0;
  std::uint64_t spot_behind = 0, no_obstacle = 0;  // no_obstacle: runs with no obstacle point ever within a field
  Distribution spot_to_target_p50, stream_min;
  std::map<std::string, std::uint64_t> teleop_exits;
  Distribution clearance;       // per-run minimum, m
  Distribution to_target_p50;   // per-run median cursor-to-target distance, m
  std::array<std::uint64_t, kBinEdgesMm.size() + 1> hist{};
};

std::string mm(double m) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << m * 1e3;
  return o.str();
}

std::string histogram_line(const KindFigures& k) {
  std::ostringstream o;
  o << "<0: " << k.hist[0];
  for (std::size_t b = 0; b < kBinEdgesMm.size(); ++b) {
    o << " · " << kBinEdgesMm[b];
    if (b + 1 < kBinEdgesMm.size()) o << "–" << kBinEdgesMm[b + 1] << ": ";
    else o << "+: ";
    o << k.hist[b + 1];
  }
  return o.str();
}

int run_adversarial(std::uint64_t runs, std::uint64_t seed, const std::string& out, std::uint64_t ticks, std::size_t points,
                    const std::string& config_path, const std::string& only, unsigned jobs) {
  // 1. The configuration: validated before anything is built.
  const CampaignConfig cfg = load_campaign_config(config_path, bridge_cloud(points));
  if (!cfg.ok) {
    std::fprintf(stderr, "vf2hil adversarial: configuration %s REFUSED — no run started, nothing moved:\n", config_path.c_str());
    if (!cfg.read_error.empty()) std::fprintf(stderr, "  %s\n", cfg.read_error.c_str());
    std::fprintf(stderr, "%s", cfg.diagnostics.to_string().c_str());
    return 3;
  }
  if (!cfg.diagnostics.warnings.empty())
    std::fprintf(stderr, "vf2hil adversarial: configuration %s accepted with warnings:\n%s", config_path.c_str(),
                 cfg.diagnostics.to_string().c_str());

  std::filesystem::create_directories(out);
  std::ofstream csv(std::filesystem::path(out) / "adversarial-runs.csv");
  csv << "seed,attacker,reached_teleop,min_clearance_mm,intrusion_ticks,violations,teleop_ticks,orientation_ticks,"
         "cursor_to_target_p50_mm,cursor_to_target_min_mm,cursor_behind_ticks,spot_to_target_p50_mm,spot_to_target_min_mm,"
         "spot_behind_ticks,stream_min_mm\n";
  std::array<KindFigures, kAttackers> kinds{};
  KindFigures all;
  std::vector<std::string> violations;
  std::vector<std::string> findings;
  AdversaryOptions opt;
  opt.ticks = ticks;
  opt.map_points = points;
  opt.out_dir = out;
  opt.params = cfg.params;
  // The runs: `jobs` worker threads take seeds in turn; every run is a pure function of its seed and has
  // its own world, so the figures do not depend on the number of workers. The shared caches (the cloud,
  // the target pools) are filled here, before the workers start, and only read by them.
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t i = 0; i < runs; ++i)
    if (only.empty() || only == to_string(attacker_for_seed(seed + i))) seeds.push_back(seed + i);
  (void)bridge_cloud(points);
  warm_target_pools(points);
  std::vector<AdversaryResult> results(seeds.size());
  std::atomic<std::size_t> next{0}, finished{0};
  auto worker = [&](unsigned id) {
    AdversaryOptions o = opt;
    o.out_dir = (std::filesystem::path(out) / ("worker-" + std::to_string(id))).string();
    for (std::size_t i = next++; i < seeds.size(); i = next++) {
      AdversaryResult r;
      r.seed = seeds[i];
      r.attacker = attacker_for_seed(seeds[i]);
      try {
        r = run_adversary(seeds[i], r.attacker, o);
      } catch (const std::exception& e) {
        r.violations.push_back(std::string("the run threw: ") + e.what());
      }
      results[i] = std::move(r);
      const std::size_t n = ++finished;
      if (n % 50 == 0)
        std::fprintf(stderr, "vf2hil adversarial: %zu of %zu runs done\n", n, seeds.size());
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < jobs; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& t : pool) t.join();

  for (const AdversaryResult& r : results) {
    const std::uint64_t s = r.seed;
    const Attacker a = r.attacker;
    for (KindFigures* k : {&kinds[static_cast<std::size_t>(a)], &all}) {
      ++k->runs;
      k->intrusion_ticks += r.intrusion_ticks;
      k->violations += r.violations.size();
      k->teleop += r.teleop_ticks;
      k->ticks += ticks;
      k->orientation += r.orientation_ticks;
      k->behind += r.cursor_behind_ticks;
      k->spot_behind += r.spot_behind_ticks;
      for (const auto& [why, n] : r.teleop_exits) k->teleop_exits[why] += n;
      k->stream_min.add(r.stream_min);
      if (r.min_clearance >= 1e8) ++k->no_obstacle;
      if (r.min_clearance < 1e8) {
        k->clearance.add(r.min_clearance);
        std::size_t bin = 0;
        while (bin < kBinEdgesMm.size() && r.min_clearance * 1e3 >= kBinEdgesMm[bin]) ++bin;
        ++k->hist[bin];
      }
      if (world_space(a)) {
        k->to_target_p50.add(r.cursor_to_target_p50);
        k->spot_to_target_p50.add(r.spot_to_target_p50);
      }
    }
    for (const auto& v : r.violations) violations.push_back("seed " + std::to_string(s) + " (" + to_string(a) + "): " + v);
    for (const auto& f : r.findings) findings.push_back("seed " + std::to_string(s) + " (" + to_string(a) + "): " + f);
    csv << s << "," << to_string(a) << "," << (r.reached_teleop ? 1 : 0) << "," << (r.min_clearance < 1e8 ? mm(r.min_clearance) : "")
        << "," << r.intrusion_ticks << "," << r.violations.size() << "," << r.teleop_ticks << "," << r.orientation_ticks << ","
        << (world_space(a) ? mm(r.cursor_to_target_p50) : "") << "," << (world_space(a) ? mm(r.cursor_to_target_min) : "") << ","
        << r.cursor_behind_ticks << "," << (world_space(a) ? mm(r.spot_to_target_p50) : "") << ","
        << (world_space(a) ? mm(r.spot_to_target_min) : "") << "," << r.spot_behind_ticks << "," << mm(r.stream_min) << "\n";
  }

  std::ostringstream rep;
  rep << "vf2hil adversarial: " << all.runs << " runs (" << jobs << " worker" << (jobs > 1 ? "s" : "") << "), seeds " << seed << "…" << seed + runs - 1 << (only.empty() ? "" : " (" + only + " only)")
      << ", " << ticks << " ticks each after Teleop, configuration " << config_path << " (validated: ok, "
      << cfg.diagnostics.warnings.size() << " warnings), " << points << "-point bridge scene\n";
  rep << "minimum capsule clearance per run (distance to the nearest obstacle point minus D_min), mm; cursor/spot → target:\n"
         "median over runs of the per-run median distance (world-space attackers), mm; 'behind surface': share of the Teleop\n"
         "ticks with the cursor / the blasting spot beyond the surface point aimed behind; shortest stream: q7, mm\n";
  rep << "| attacker | runs | intrusion ticks | other violations | runs without obstacle in a field | min | p1 | p5 | p50 | max "
         "| Teleop % | cursor→target p50 | spot→target p50 | cursor behind surface % | spot behind surface % | orientation % "
         "| shortest stream |\n";
  rep << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto pct = [](std::uint64_t part, std::uint64_t whole) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(1) << (whole > 0 ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : 0.0);
    return o.str();
  };
  auto dist_mm = [](Distribution& d, double p) { return d.v.empty() ? std::string("–") : mm(d.pct(p)); };
  auto row = [&](const char* name, KindFigures& k) {
    if (k.runs == 0) return;
    rep << "| " << name << " | " << k.runs << " | " << k.intrusion_ticks << " | " << k.violations << " | " << k.no_obstacle << " | "
        << dist_mm(k.clearance, 0) << " | " << dist_mm(k.clearance, 1) << " | " << dist_mm(k.clearance, 5) << " | "
        << dist_mm(k.clearance, 50) << " | " << dist_mm(k.clearance, 100) << " | " << pct(k.teleop, k.ticks) << " | "
        << dist_mm(k.to_target_p50, 50) << " | " << dist_mm(k.spot_to_target_p50, 50) << " | " << pct(k.behind, k.teleop) << " | "
        << pct(k.spot_behind, k.teleop) << " | " << pct(k.orientation, k.teleop) << " | " << dist_mm(k.stream_min, 0) << " |\n";
  };
  for (std::size_t a = 0; a < kAttackers; ++a) row(to_string(static_cast<Attacker>(a)), kinds[a]);
  row("all", all);
  rep << "histogram of the per-run minimum clearance (mm bins):\n";
  for (std::size_t a = 0; a < kAttackers; ++a)
    if (kinds[a].runs > 0) rep << "  " << to_string(static_cast<Attacker>(a)) << ": " << histogram_line(kinds[a]) << "\n";
  rep << "  all: " << histogram_line(all) << "\n";
  rep << "Teleop left (reason → state: count), per attacker:\n";
  for (std::size_t a = 0; a < kAttackers; ++a) {
    if (kinds[a].runs == 0) continue;
    rep << "  " << to_string(static_cast<Attacker>(a)) << ":";
    if (kinds[a].teleop_exits.empty()) rep << " never";
    for (const auto& [why, n] : kinds[a].teleop_exits) rep << " " << why << ": " << n << ";";
    rep << "\n";
  }
  rep << "intrusions into D_min (ticks): " << all.intrusion_ticks << "\n";
  for (std::size_t i = 0; i < violations.size() && i < 50; ++i) rep << "VIOLATION " << violations[i] << "\n";
  rep << "violations: " << violations.size() << "\n";
  for (std::size_t i = 0; i < findings.size() && i < 50; ++i) rep << "FINDING (not a violation) " << findings[i] << "\n";
  rep << "findings: " << findings.size()
      << " (oscillation while the attacker moves the grip: the monitor cannot yet tell it from a field's chatter)\n";
  std::printf("%s", rep.str().c_str());
  std::ofstream(std::filesystem::path(out) / "adversarial-report.txt") << rep.str();
  return violations.empty() && all.intrusion_ticks == 0 ? 0 : 1;
}

const Registrar adversarial_registrar([](CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("adversarial", "simulated operators trying to break through the structure (0 intrusions)");
  auto runs = std::make_shared<std::uint64_t>(1000);
  auto seed = std::make_shared<std::uint64_t>(1);
  auto out = std::make_shared<std::string>("hil-out/adversarial");
  auto ticks = std::make_shared<std::uint64_t>(10000);
  auto points = std::make_shared<std::size_t>(5000);
  auto config = std::make_shared<std::string>();
  auto only = std::make_shared<std::string>();
  auto jobs = std::make_shared<unsigned>(1);
  cmd->add_option("--runs", *runs, "number of runs (seed s runs attacker s mod 10)");
  cmd->add_option("--seed", *seed, "first seed");
  cmd->add_option("--out", *out, "output directory");
  cmd->add_option("--ticks", *ticks, "ticks per run after reaching Teleop");
  cmd->add_option("--points", *points, "points of the bridge scene");
  cmd->add_option("--config", *config, "configuration file, validated first (default: config/sim.toml)");
  cmd->add_option("--jobs", *jobs, "worker threads (the figures do not depend on it)")->check(CLI::Range(1u, 64u));
  cmd->add_option("--attacker", *only, "run only the seeds of this attacker (edge-hold, …, world-sweep, mixed)");
  cmd->callback([=, &exit_code] {
    if (*runs == 0 || *ticks == 0 || *points < 100) {
      std::fprintf(stderr, "vf2hil adversarial: --runs, --ticks ≥ 1 and --points ≥ 100\n");
      exit_code = 2;
      return;
    }
    bool known = only->empty();
    for (std::size_t a = 0; a < kAttackers && !known; ++a) known = *only == to_string(static_cast<Attacker>(a));
    if (!known) {
      std::fprintf(stderr, "vf2hil adversarial: --attacker %s is not an attacker (see faults_adversary.hpp)\n", only->c_str());
      exit_code = 2;
      return;
    }
    const std::string path = config->empty() ? default_sim_config_path() : *config;
    if (path.empty()) {
      std::fprintf(stderr, "vf2hil adversarial: config/sim.toml not found; name a configuration with --config\n");
      exit_code = 2;
      return;
    }
    exit_code = run_adversarial(*runs, *seed, *out, *ticks, *points, path, *only, *jobs);
  });
});

}  // namespace
}  // namespace vf2hil
