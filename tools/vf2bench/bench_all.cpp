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
#include <cstring>
#include <ctime>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "bench_json.hpp"
#include "bench_registry.hpp"
#include "bench_stats.hpp"

namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: vf2bench all [--json FILE] [--quick] [--only NAME,NAME,...]\n"
               "  Runs kin, step, loop, link and mapload in one process and writes one JSON document to FILE\n"
               "  ('-' = stdout, the summary then goes to stderr), with a human summary on stdout.\n"
               "  --quick: the CI size (well under a minute); each benchmark states what it reduces.\n");
}

int run_all(int argc, char** argv) {
  std::string json_path;
  std::string only;
  vf2bench::SuiteOptions suite;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      usage(stdout);
      return 0;
    } else if (a == "--quick") {
      suite.quick = true;
    } else if (a == "--json" && i + 1 < argc) {
      json_path = argv[++i];
    } else if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else {
      std::fprintf(stderr, "vf2bench all: unknown option or missing value '%s'\n", a.c_str());
      usage(stderr);
      return 2;
    }
  }
  std::vector<const vf2bench::Command*> plan;
  for (const auto& c : vf2bench::registry())
    if (c.collect) plan.push_back(&c);
  std::sort(plan.begin(), plan.end(), [](const auto* a, const auto* b) { return a->suite_order < b->suite_order; });
  if (!only.empty()) {
    std::vector<const vf2bench::Command*> chosen;
    for (std::size_t pos = 0; pos < only.size();) {
      const std::size_t end = std::min(only.find(',', pos), only.size());
      const std::string name = only.substr(pos, end - pos);
      const vf2bench::Command* found = nullptr;
      for (const auto* c : plan)
        if (c->name == name) found = c;
      if (found == nullptr) {
        std::fprintf(stderr, "vf2bench all: --only: '%s' is not a suite benchmark\n", name.c_str());
        return 2;
      }
      chosen.push_back(found);
      pos = end + 1;
    }
    plan = chosen;
  }

  std::FILE* text = json_path == "-" ? stderr : stdout;  // the human summary
  const auto t0 = std::chrono::steady_clock::now();
  vf2bench::Json doc = vf2bench::Json::object();
  doc.set("schema", "vf2bench-all/1");
  doc.set("machine", vf2bench::machine_description());
  doc.set("started_utc", utc_now());
  doc.set("quick", suite.quick);
  vf2bench::Json benchmarks = vf2bench::Json::object();
  vf2bench::Json all_targets = vf2bench::Json::array();
  bool all_met = true;
  bool any_error = false;
  std::fprintf(text, "vf2bench all%s — %s\n", suite.quick ? " --quick" : "", vf2bench::machine_description().c_str());
  std::fflush(text);
  for (const auto* c : plan) {
    const auto b0 = std::chrono::steady_clock::now();
    vf2bench::Json entry = vf2bench::Json::object();
    vf2bench::Section s;
    std::string error;
    try {
      s = c->collect(suite);
    } catch (const std::exception& e) {
      error = e.what();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - b0).count();
    entry.set("wall_s", wall);
    entry.set("quick_reduces", s.quick_reduces);
    if (!error.empty()) {
      entry.set("error", error);
      any_error = true;
    }
    entry.set("results", std::move(s.results));
    vf2bench::Json targets = vf2bench::Json::array();
    for (const auto& t : s.targets) {
      targets.push(t.to_json());
      vf2bench::Json tagged = t.to_json();
      vf2bench::Json with_name = vf2bench::Json::object();
      with_name.set("benchmark", c->name);
      for (std::size_t k = 0; k < tagged.keys().size(); ++k) with_name.set(tagged.keys()[k], tagged.items()[k]);
      all_targets.push(std::move(with_name));
      all_met = all_met && t.met();
    }
    entry.set("targets", std::move(targets));
    benchmarks.set(c->name, std::move(entry));

    std::fprintf(text, "\n== %s (%.1f s)%s\n", c->name.c_str(), wall, error.empty() ? "" : "  ERROR");
    if (!error.empty()) std::fprintf(text, "  could not run: %s\n", error.c_str());
    for (const auto& line : s.summary) std::fprintf(text, "  %s\n", line.c_str());
    for (const auto& t : s.targets) std::fprintf(text, "  target %s\n", t.describe().c_str());
    if (!s.quick_reduces.empty()) std::fprintf(text, "  (--quick: %s)\n", s.quick_reduces.c_str());
    std::fflush(text);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  doc.set("wall_s", total);
  doc.set("all_targets_met", all_met);
  doc.set("benchmarks", std::move(benchmarks));
  doc.set("targets", std::move(all_targets));

  int met = 0, missed = 0;
  for (const auto& t : doc.find("targets")->items()) (t.find("met")->boolean() ? met : missed) += 1;
  std::fprintf(text, "\n%d targets met, %d missed; %.1f s in all\n", met, missed, total);
  if (!json_path.empty()) {
    const std::string out = doc.dump(2) + "\n";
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
