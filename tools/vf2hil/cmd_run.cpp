// vf2hil list | run: runs named scenarios, writes per run telemetry.csv, summary.json, report.md and
// (when python3-matplotlib is there) PNG plots, and view.mcap (the operator view's channels, tools/viewer),
// into DIR/NAME/. The plots of every scenario run are
// drawn at the end, by one plot_run.py process.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "hil_commands.hpp"
#include "vf2/hil/scenario.hpp"
#include "vf2/runtime/view_snapshot.hpp"
#include "vf2/viewer/mcap_recorder.hpp"

namespace vf2hil {
namespace {

// The plot script: the source tree's when it is there (a build), else the installed copy.
std::string plot_script() {
  for (const char* dir : {VF2HIL_PLOT_DIR, VF2HIL_INSTALLED_PLOT_DIR}) {
    const auto p = std::filesystem::path(dir) / "plot_run.py";
    if (std::filesystem::exists(p)) return p.string();
  }
  return {};
}

// python3-matplotlib (Debian) under /usr/bin/python3: checked once per process.
bool can_plot() {
  static const int ok = std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0 ? 1 : 0;
  return ok == 1 && !plot_script().empty();
}

// Arguments go through the shell: quote them for it.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

}  // namespace

// The plots of the run directories `dirs`, all by ONE plot_run.py: python's start and the matplotlib
// import (≈ 1.5 s) would otherwise be paid per scenario, most of a quick scenario's plotting time.
bool make_plots(const std::vector<std::string>& dirs) {
  if (dirs.empty()) return true;
  if (!can_plot()) {
    std::printf("  plots: skipped (/usr/bin/python3 cannot import matplotlib: install python3-matplotlib)\n");
    return false;
  }
  std::fflush(stdout);
  std::string cmd = "/usr/bin/python3 " + shell_quote(plot_script());
  std::string listed;
  for (const std::string& d : dirs) {
    cmd += " " + shell_quote(d);
    listed += (listed.empty() ? "" : ", ") + d;
  }
  if (std::system(cmd.c_str()) != 0) {
    std::printf("  plots: plot_run.py failed for some of %s (its message above names which)\n", listed.c_str());
    return false;
  }
  return true;
}

namespace {

// Runs one scenario into OUT/NAME/ and prints its summary; its directory is added to `to_plot` when it
// wrote a telemetry.csv. Returns 0 when it passed.
// With a negative control (`control`, one of info.negative_controls) the run must FAIL, with a failure
// naming the criterion the control breaks: then it returns 0 (the criterion can fail), else 1.
int run_one(const vf2::hil::ScenarioInfo& info, const std::string& out, std::uint64_t seed, bool quick,
            const std::string& compression, std::vector<std::string>& to_plot,
            const vf2::hil::NegativeControl* control = nullptr) {
  // The scenario's own lines (its figures, printed while it runs) stand under its own header.
  std::printf("=== %s%s%s ===\n", info.name.c_str(), control ? " — negative control " : "",
              control ? control->name.c_str() : "");
  if (control != nullptr) std::printf("  wrong input: %s; must fail: \"%s\"\n", control->wrong_input.c_str(), control->must_fail.c_str());
  std::fflush(stdout);
  vf2::hil::ScenarioOptions opt;
  if (control != nullptr) opt.negative_control = control->name;
  opt.out_dir = (std::filesystem::path(out) / info.name).string();
  opt.seed = seed;
  opt.quick = quick;
  opt.live_status = false;
  // The same channels as the live view, 30 snapshots per simulated second, into view.mcap.
  vf2::runtime::ViewPublisher view(33'333'333);
  vf2::viewer::McapRecorder recorder(view);
  std::filesystem::create_directories(opt.out_dir);
  const std::string mcap = (std::filesystem::path(opt.out_dir) / "view.mcap").string();
  std::string mcap_error;
  vf2::viewer::McapOptions mcap_options;
  mcap_options.compression = compression;
  if (recorder.open(mcap, mcap_error, mcap_options)) {
    recorder.start();
    opt.view = &view;
  } else {
    std::fprintf(stderr, "vf2hil: %s: no MCAP recording: %s\n", info.name.c_str(), mcap_error.c_str());
  }
  vf2::hil::ScenarioSummary s;
  try {
    s = info.run(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vf2hil: %s could not run: %s\n", info.name.c_str(), e.what());
    return 1;
  }
  std::uint64_t snapshots = 0, messages = 0;
  if (opt.view != nullptr) {
    const vf2::viewer::McapRecordSummary r = recorder.finish();
    snapshots = r.snapshots;
    messages = r.messages;
    if (r.snapshots == 0) std::filesystem::remove(mcap);  // no control task ran (e.g. table-4-1: the link alone)
    if (!r.error.empty() || r.dropped > 0)
      s.failures.push_back("view.mcap incomplete: " + (r.error.empty() ? std::to_string(r.dropped) + " snapshot(s) dropped" : r.error));
    s.passed = s.passed && r.error.empty() && r.dropped == 0;
  }
  if (!vf2::hil::write_summary_json(s, s.summary_json)) {
    s.failures.push_back("summary.json could not be written to " + s.summary_json);
    s.passed = false;
  }
  std::printf("%s", vf2::hil::format_summary(s).c_str());
  if (opt.view != nullptr)  // a loss is named among the failures above
    std::printf("  MCAP recording        %s\n",
                snapshots > 0 ? (mcap + " (" + std::to_string(messages) + " messages, " + std::to_string(snapshots) + " snapshots, " +
                                 (compression.empty() ? "uncompressed" : compression) + " chunks)").c_str()
                              : "none (this scenario runs no control task)");
  if (!s.telemetry_csv.empty()) to_plot.push_back(opt.out_dir);
  if (control != nullptr) {
    bool named = false;
    for (const std::string& f : s.failures) named = named || f.find(control->must_fail) != std::string::npos;
    std::printf("  negative control      %s\n", named ? "the criterion failed, as it must (it can fail)"
                                                      : s.passed ? "THE RUN PASSED: the criterion did not fail"
                                                                 : "the run failed, but not with the criterion named above");
    return named ? 0 : 1;
  }
  return s.passed ? 0 : 1;
}

const Registrar run_registrar([](CLI::App& app, int& exit_code) {
  CLI::App* list = app.add_subcommand("list", "the scenarios and what each reproduces");
  list->callback([&exit_code] {
    for (const auto& s : vf2::hil::scenarios()) {
      std::printf("%-22s %s\n", s.name.c_str(), s.description.c_str());
      for (const auto& c : s.negative_controls)
        std::printf("%-22s   negative control %s: %s\n", "", c.name.c_str(), c.wrong_input.c_str());
    }
    exit_code = 0;
  });
  CLI::App* run = app.add_subcommand("run", "run one scenario (NAME) or all of them (--all)");
  auto name = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>("hil-out");
  auto seed = std::make_shared<std::uint64_t>(1);
  auto all = std::make_shared<bool>(false);
  auto quick = std::make_shared<bool>(false);
  auto control = std::make_shared<std::string>();
  auto record_compression = std::make_shared<std::string>("zstd");
  run->add_option("name", *name, "scenario name (see `vf2hil list`)");
  run->add_option("--negative-control", *control,
                  "run NAME with one of its deliberately wrong inputs (`vf2hil list` names them): exit 0 only if the "
                  "criterion it targets FAILS");
  run->add_option("--out", *out, "output directory (one sub-folder per scenario)");
  run->add_option("--seed", *seed, "seed of the simulated operator and scene");
  run->add_flag("--all", *all, "run every scenario");
  run->add_flag("--quick", *quick, "the CI-sized variants");
  run->add_option("--record-compression", *record_compression, "compression of view.mcap's chunks: zstd (default) or none")
      ->check(CLI::IsMember({"zstd", "none"}));
  run->callback([=, &exit_code] {
    if (*all == !name->empty()) {
      std::fprintf(stderr, "vf2hil run: give a scenario NAME or --all\n");
      exit_code = 2;
      return;
    }
    int failed = 0;
    std::vector<std::string> to_plot;
    if (*all && !control->empty()) {
      std::fprintf(stderr, "vf2hil run: --negative-control needs one scenario NAME, not --all\n");
      exit_code = 2;
      return;
    }
    for (const auto& s : vf2::hil::scenarios()) {
      if (!*all && s.name != *name) continue;
      const vf2::hil::NegativeControl* nc = nullptr;
      if (!control->empty()) {
        for (const auto& c : s.negative_controls)
          if (c.name == *control) nc = &c;
        if (nc == nullptr) {
          std::string known;
          for (const auto& c : s.negative_controls) known += (known.empty() ? "" : ", ") + c.name;
          std::fprintf(stderr, "vf2hil run: %s has no negative control '%s' (%s)\n", s.name.c_str(), control->c_str(),
                       known.empty() ? "it has none" : ("it has: " + known).c_str());
          exit_code = 2;
          return;
        }
      }
      failed += run_one(s, *out, *seed, *quick, *record_compression == "none" ? "" : *record_compression, to_plot, nc) != 0;
      if (!*all) {
        make_plots(to_plot);
        exit_code = failed ? 1 : 0;
        return;
      }
    }
    if (!*all) {
      std::fprintf(stderr, "vf2hil: unknown scenario '%s' (see vf2hil list)\n", name->c_str());
      exit_code = 2;
      return;
    }
    make_plots(to_plot);
    std::printf("%d scenario(s) failed\n", failed);
    exit_code = failed ? 1 : 0;
  });
});

}  // namespace
}  // namespace vf2hil
