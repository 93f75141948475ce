// vf2hil soak --seconds N: the sim board in REAL time (rtos::RealtimeRunner, as boards/bridge_pc runs the
// bridge PC), the operator moving the grip in Teleop for N seconds. Samples the resident set size from
// /proc/self/statm every second: after init (Teleop reached + 3 s warm-up) it must not grow. Reports the
// overruns against the supervisor's budget (per one-second window: none may exceed it), the wake-up
// latency and compute-time percentiles, and the counters of every driver, mock and the telemetry.
// The one-hour run: `vf2hil soak --seconds 3600`; CI runs 60 s.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "vf2/hil/faults_common.hpp"
#include "hil_commands.hpp"
#include "vf2/rtos/executor.hpp"

namespace vf2hil {
namespace {

using namespace vf2::hil::faults;
using namespace vf2;

// Resident set size in bytes (/proc/self/statm field 2, in pages); 0 if unreadable.
std::uint64_t rss_bytes() {
  std::ifstream f("/proc/self/statm");
  std::uint64_t size = 0, resident = 0;
  if (!(f >> size >> resident)) return 0;
  return resident * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

// The sim world's tick on the real-time thread: the operator's grip, the mocks, the control task. The
// drivers and mocks were powered on at simulated time 0, so real CLOCK_MONOTONIC times are shifted to
// start there (one period after power-on).
struct SoakTask final : rtos::Task {
  hil::SimWorld* w = nullptr;
  Nanoseconds offset = -1;
  std::atomic<std::uint64_t> ticks{0};
  std::atomic<bool> homing{true};
  // The runner's counters reach the control task on the real-time thread before every tick, as on the
  // bridge PC (where the ControlApp is the runner's task): the budget sees each overrun the next tick.
  void begin_cycle(const rtos::CycleCounters& before) noexcept override { w->app->begin_cycle(before); }
  void tick(Nanoseconds now) override {
    if (offset < 0) offset = now - kMs;
    const Nanoseconds t = now - offset;
    const std::uint64_t k = ticks.fetch_add(1, std::memory_order_relaxed);
    const double s = static_cast<double>(t) * 1e-9;
    mocks::MockFalcon& f = w->board->falcon_mock();
    if (homing.load(std::memory_order_relaxed)) (void)f.set_grip_position(Vec3(0, 0, 0.04 * std::sin(kPi * std::fmin(s, 0.6) / 0.6)));
    else (void)f.set_grip_position(Vec3(0.02 * std::sin(2 * kPi * 0.31 * s), 0.02 * std::sin(2 * kPi * 0.23 * s),
                                        0.015 + 0.025 * std::sin(2 * kPi * 0.41 * s)));
    f.set_buttons(0x1);
    (void)k;
    w->board->step_devices(t);
    w->app->tick(t);
  }
};

int run_soak(double seconds, const std::string& out, bool budget_advisory) {
  std::filesystem::create_directories(out);
  hil::ScenarioOptions opt;
  opt.out_dir = (std::filesystem::path(out) / "run").string();
  opt.live_status = false;
  hil::SimWorld w(opt, bridge_cloud(5000));
  w.telemetry->start_writer();
  SoakTask task;
  task.w = &w;
  rtos::RealtimeRunnerConfig rc;
  rc.schedule.period = static_cast<Nanoseconds>(w.params.dt * 1e9);
  rtos::RealtimeRunner runner(task, rc);
  const std::uint64_t rss_before = rss_bytes();
  const rtos::RtReport rt = runner.start();
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  double last_reset = -1e9, last_teleop = -1e9;
  std::uint64_t reset_requests = 0, teleop_samples = 0, state_samples = 0;
  double teleop_at = -1, next_sample = 0;
  std::uint64_t rss_init = 0, rss_max = 0, rss_last = 0, samples = 0, teleop_requests = 0;
  std::uint64_t budget_trips = 0, transitions = 0;
  // For the report only (the budget itself is the control task's sliding window, fed per tick through
  // begin_cycle): overruns per one-second window of the main loop (10 samples of 100 ms).
  std::uint64_t window_start_overruns = 0, windows = 0, windows_over_budget = 0, worst_window = 0;
  int window_samples = 0;
  SafetyState prev = SafetyState::Boot;
  std::ostringstream states;
  while (elapsed() < seconds) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::uint64_t overruns_now = runner.stats().counters.overruns;
    if (++window_samples == 10) {
      const std::uint64_t in_window = overruns_now - window_start_overruns;
      worst_window = std::max(worst_window, in_window);
      if (in_window > w.params.overrun_budget) ++windows_over_budget;
      ++windows;
      window_start_overruns = overruns_now;
      window_samples = 0;
    }
    const double e = elapsed();
    const SafetyState s = w.app->state();
    if (s != prev) {
      // The first 40 transitions in words (a long run under load could flip many times).
      if (++transitions <= 40) states << " " << vf2::to_string(s) << "@" << static_cast<int>(e * 10) / 10.0 << "s";
      else if (transitions == 41) states << " …";
      // Only the state is read across threads (an atomic); in a soak nothing but the overrun budget
      // leads to Fault, so entries into Fault count the budget stops.
      if (s == SafetyState::Fault) ++budget_trips;
      prev = s;
    }
    // The operator, like a person: resets whatever stopped the run (the power-up latch, an overrun-budget
    // Fault under load, a heartbeat stop after a stall) and asks for Teleop again — once a second for as
    // long as it takes. (Fixed after the first one-hour run: a single reset refused while the cause was
    // still present left that run in Fault for 58 of its 60 minutes; see RELIABILITY.md.)
    if (e > 0.8 && (s == SafetyState::Fault || s == SafetyState::EStopLatched || s == SafetyState::Hold) &&
        e - last_reset >= 1.0) {
      w.app->request(runtime::Request::Reset);
      last_reset = e;
      ++reset_requests;
    }
    if (s == SafetyState::Ready && e - last_teleop >= 1.0) {
      task.homing = false;
      w.app->request(runtime::Request::Teleop);
      last_teleop = e;
      ++teleop_requests;
    }
    if (s == SafetyState::Teleop && teleop_at < 0) teleop_at = e;
    if (s == SafetyState::Teleop) ++teleop_samples;
    ++state_samples;
    if (e >= next_sample) {
      next_sample = e + 1.0;
      rss_last = rss_bytes();
      if (teleop_at >= 0 && e >= teleop_at + 3.0) {
        if (rss_init == 0) rss_init = rss_last;
        rss_max = std::max(rss_max, rss_last);
        ++samples;
      }
    }
  }
  runner.stop();
  const rtos::ExecutorStats es = runner.stats();
  hil::ScenarioSummary sum;
  w.finish(sum);
  const auto& st = w.app->stats();
  const auto& lc = w.board->robot().counters();
  const auto& sc = static_cast<drivers::estop_can::SafetyIoNode&>(w.board->safety()).counters();
  const auto& hh = w.app->haptic_sample().health;
  const std::int64_t growth = rss_init == 0 ? 0 : static_cast<std::int64_t>(rss_max) - static_cast<std::int64_t>(rss_init);
  const double secs = elapsed();
  std::ostringstream rep;
  rep << "vf2hil soak: " << secs << " s in real time (RealtimeRunner, period " << rc.schedule.period / 1000 << " us, SCHED_FIFO "
      << (rt.fifo_granted ? "granted" : "NOT granted (unprivileged: SCHED_OTHER)") << ")\n";
  rep << "states:" << states.str() << "\n";
  rep << "cycles " << es.counters.cycles << ", overruns " << es.counters.overruns << " ("
      << (es.counters.cycles ? 100.0 * static_cast<double>(es.counters.overruns) / static_cast<double>(es.counters.cycles) : 0.0)
      << " %), skipped releases " << es.counters.skipped_releases << ", overrun-budget stops " << budget_trips
      << " (budget " << w.params.overrun_budget << "/s)\n";
  // What the budget counted: the runner's overruns as handed to the task before each tick (the last
  // tick's own overrun, if any, is never seen — there is no next tick).
  const std::uint64_t budget_saw = w.app->overruns();
  rep << "overruns the control task's budget saw (per tick, begin_cycle): " << budget_saw << " of the runner's "
      << es.counters.overruns << "\n";
  rep << "operator: " << reset_requests << " resets, " << teleop_requests << " teleop requests; in Teleop "
      << (state_samples ? 100.0 * static_cast<double>(teleop_samples) / static_cast<double>(state_samples) : 0.0)
      << " % of the 100 ms samples\n";
  rep << "overruns per 1 s window: worst " << worst_window << ", windows over the budget " << windows_over_budget << " of "
      << windows << "; state transitions " << transitions << "\n";
  auto us = [](vf2::hal::Nanoseconds ns) { return static_cast<double>(ns) * 1e-3; };
  rep << "wake latency (release → wake), us: p50 " << us(es.wake_latency.p50) << ", p99 " << us(es.wake_latency.p99) << ", p99.9 "
      << us(es.wake_latency.p999) << ", max " << us(es.wake_latency.max) << " (" << es.wake_latency.overflow << " ≥ 10 ms)\n";
  rep << "tick compute (wake → end), us: p50 " << us(es.compute.p50) << ", p99 " << us(es.compute.p99) << ", p99.9 "
      << us(es.compute.p999) << ", max " << us(es.compute.max) << "; worst overrun " << us(es.counters.worst_overrun)
      << " us, late wake-ups " << es.counters.late_wakeups << "\n";
  rep << "RSS: before start " << rss_before / 1024 << " KiB, at init " << rss_init / 1024 << " KiB, max after init "
      << rss_max / 1024 << " KiB, last " << rss_last / 1024 << " KiB, growth after init " << growth / 1024 << " KiB over "
      << samples << " samples\n";
  rep << "control: ticks " << st.ticks << ", robot commands " << st.robot_commands << ", intrusions " << st.intrusion_ticks
      << ", controller refusals " << st.controller_refusals << ", haptic faults " << st.haptic_faults << ", e-stop events "
      << st.estop_events << ", min clearance "
      << (st.min_clearance < 1e8 ? std::to_string(st.min_clearance * 1e3) + " mm" : std::string("not measured")) << "\n";
  rep << "robot link: frames sent " << lc.frames_sent << ", received " << lc.frames_received << ", reply timeouts "
      << lc.reply_timeouts << ", checksum errors " << lc.checksum_errors << ", malformed " << lc.malformed_frames
      << ", send overruns " << lc.send_overruns << "\n";
  rep << "safety node: heartbeats " << sc.heartbeats_received << ", TPDOs " << sc.tpdos_received << ", error frames "
      << sc.error_frames << ", stops latched " << sc.stops_latched << "\n";
  rep << "falcon: packets " << hh.packets_received << ", bad " << hh.bad_packets << ", late reads " << hh.late_reads << "\n";
  rep << "telemetry: " << sum.telemetry_records << " records written, " << sum.telemetry_dropped << " dropped (counted)\n";
  std::vector<std::string> failures;
  if (teleop_at < 0) failures.push_back("never reached Teleop");
  if (samples < 2) failures.push_back("too few RSS samples after init (run longer than ~8 s)");
  if (growth > 0) failures.push_back("RSS grew by " + std::to_string(growth / 1024) + " KiB after init");
  if (st.intrusion_ticks > 0) failures.push_back("intrusions into D_min");
  if (budget_saw + 1 < es.counters.overruns || budget_saw > es.counters.overruns)
    failures.push_back("the control task's budget saw " + std::to_string(budget_saw) + " overruns, the runner counted " +
                       std::to_string(es.counters.overruns) + " (they must reach the task every tick)");
  // "No overruns beyond the budget": no one-second window over it, and the supervisor never stopped on it.
  if (windows_over_budget > 0 || budget_trips > 0) {
    const std::string what = "overrun budget exceeded: " + std::to_string(windows_over_budget) + " window(s), " +
                             std::to_string(budget_trips) + " stop(s)";
    // --budget-advisory (the CI run on a shared VM, whose scheduler stalls the thread for tens of ms even
    // when idle): reported, not a failure. The documented long run on the target machine is strict.
    if (budget_advisory)
      rep << "NOTE " << what << " (advisory: --budget-advisory)\n";
    else
      failures.push_back(what);
  }
  for (const auto& f : failures) rep << "FAIL " << f << "\n";
  rep << (failures.empty() ? "soak: pass\n" : "soak: FAIL\n");
  std::printf("%s", rep.str().c_str());
  std::ofstream(std::filesystem::path(out) / "soak-report.txt") << rep.str();
  return failures.empty() ? 0 : 1;
}

const Registrar soak_registrar([](CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("soak", "real-time soak of the sim board: RSS growth, overruns, counters");
  auto seconds = std::make_shared<double>(60.0);
  auto out = std::make_shared<std::string>("hil-out/soak");
  cmd->add_option("--seconds", *seconds, "duration (the documented long run: 3600)");
  cmd->add_option("--out", *out, "output directory");
  auto budget_advisory = std::make_shared<bool>(false);
  cmd->add_flag("--budget-advisory", *budget_advisory,
                "report overrun-budget windows without failing (a machine that cannot keep real time, e.g. CI's VM)");
  cmd->callback([=, &exit_code] {
    if (!(*seconds >= 10.0)) {
      std::fprintf(stderr, "vf2hil soak: --seconds must be ≥ 10\n");
      exit_code = 2;
      return;
    }
    exit_code = run_soak(*seconds, *out, *budget_advisory);
  });
});

}  // namespace
}  // namespace vf2hil
