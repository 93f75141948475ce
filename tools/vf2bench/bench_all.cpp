// vf2bench all [--json FILE] [--quick] [--only a,b]: every benchmark that registered a collector
// (kin, step, loop, link, mapload), one after the other in one process, into ONE JSON document, and a
// human summary on stdout. The document (schema "vf2bench-all/1", README.md describes it):
//   {"schema", "machine", "started_utc", "quick", "wall_s", "all_targets_met",
//    "benchmarks": {"<name>": {"wall_s", "quick_reduces", "error"?, "results": {...}, "targets": [...]}},
//    "targets": [{"benchmark", "name", "value", "limit", "unit", "comparison", "met", "ratio_to_limit"}]}
// Exit code: 0 when every benchmark ran (targets missed are reported, not failures: the machine is
// shared and timing is not a pass criterion), 1 when one could not run, 2 usage.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "bench_registry.hpp"
#include "bench_stats.hpp"
#include "vf2/rtos/monotonic_clock.hpp"
#include "vf2/tools/cli_main.hpp"

namespace {

// The suite: every registered benchmark with a collector, in suite order.
std::vector<const vf2bench::Command*> suite_plan() {
  std::vector<const vf2bench::Command*> plan;
  for (const auto& c : vf2bench::registry())
    if (c.collect) plan.push_back(&c);
  std::sort(plan.begin(), plan.end(), [](const auto* a, const auto* b) { return a->suite_order < b->suite_order; });
  return plan;
}

int run_all(int argc, char** argv) {
  std::vector<const vf2bench::Command*> plan = suite_plan();
  std::vector<std::string> suite_names;
  for (const auto* c : plan) suite_names.push_back(c->name);

  CLI::App app{"Runs kin, step, loop, link and mapload in one process and writes one JSON document (schema "
               "vf2bench-all/1), with a human summary on stdout.",
               "vf2bench all"};
  std::string json_path;
  std::vector<std::string> only;
  vf2bench::SuiteOptions suite;
  app.add_option("--json", json_path, "write the JSON document to FILE ('-' = stdout; the summary then goes to stderr)")
      ->type_name("FILE");
  app.add_flag("--quick", suite.quick, "the CI size (well under a minute); each benchmark states what it reduces");
  app.add_option("--only", only, "run only these suite benchmarks, in this order")
      ->delimiter(',')
      ->check(CLI::IsMember(suite_names))
      ->type_name("NAME,...");
  if (auto code = vf2::tools::parse_command_line(app, argc, argv)) return *code;
  if (!only.empty()) {
    std::vector<const vf2bench::Command*> chosen;
    for (const std::string& name : only)
      for (const auto* c : plan)
        if (c->name == name) chosen.push_back(c);
    plan = chosen;
  }

  std::FILE* text = json_path == "-" ? stderr : stdout;  // the human summary
  const auto t0 = std::chrono::steady_clock::now();
  vf2bench::Json doc{{"schema", "vf2bench-all/1"},
                     {"machine", vf2bench::machine_description()},
                     {"started_utc", vf2::rtos::utc_time_text(vf2::rtos::kUtcIso)},
                     {"quick", suite.quick}};
  vf2bench::Json benchmarks = vf2bench::Json::object();
  vf2bench::Json all_targets = vf2bench::Json::array();
  bool all_met = true;
  bool any_error = false;
  std::fprintf(text, "vf2bench all%s — %s\n", suite.quick ? " --quick" : "", vf2bench::machine_description().c_str());
  std::fflush(text);
  for (const auto* c : plan) {
    const auto b0 = std::chrono::steady_clock::now();
    vf2bench::Section s;
    std::string error;
    try {
      s = c->collect(suite);
    } catch (const std::exception& e) {
      error = e.what();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - b0).count();
    vf2bench::Json entry{{"wall_s", wall}, {"quick_reduces", s.quick_reduces}};
    if (!error.empty()) {
      entry["error"] = error;
      any_error = true;
    }
    entry["results"] = std::move(s.results);
    entry["targets"] = vf2bench::to_json(s.targets);
    // The top-level list: each target again, with the benchmark's name first.
    for (const auto& t : s.targets) {
      vf2bench::Json tagged{{"benchmark", c->name}};
      const vf2bench::Json fields = t.to_json();
      for (const auto& [key, value] : fields.items()) tagged[key] = value;
      all_targets.push_back(std::move(tagged));
      all_met = all_met && t.met();
    }
    benchmarks[c->name] = std::move(entry);

    std::fprintf(text, "\n== %s (%.1f s)%s\n", c->name.c_str(), wall, error.empty() ? "" : "  ERROR");
    if (!error.empty()) std::fprintf(text, "  could not run: %s\n", error.c_str());
    for (const auto& line : s.summary) std::fprintf(text, "  %s\n", line.c_str());
    for (const auto& t : s.targets) std::fprintf(text, "  target %s\n", t.describe().c_str());
    if (!s.quick_reduces.empty()) std::fprintf(text, "  (--quick: %s)\n", s.quick_reduces.c_str());
    std::fflush(text);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int met = 0, missed = 0;
  for (const auto& t : all_targets) (t.at("met").get<bool>() ? met : missed) += 1;
  doc["wall_s"] = total;
  doc["all_targets_met"] = all_met;
  doc["benchmarks"] = std::move(benchmarks);
  doc["targets"] = std::move(all_targets);

  std::fprintf(text, "\n%d targets met, %d missed; %.1f s in all\n", met, missed, total);
  if (!json_path.empty()) {
    const std::string out = vf2::tools::json_text(doc) + "\n";
    if (json_path == "-") {
      std::fputs(out.c_str(), stdout);
    } else {
      std::ofstream f(json_path, std::ios::trunc);
      f << out;
      f.close();
      if (!f) {
        std::fprintf(stderr, "vf2bench all: cannot write %s\n", json_path.c_str());
        return 1;
      }
      std::fprintf(text, "JSON: %s\n", json_path.c_str());
    }
  }
  return any_error ? 1 : 0;
}

const vf2bench::Registrar kAllRegistrar{"all", "every benchmark into one JSON document (--json FILE --quick)", run_all};

}  // namespace
