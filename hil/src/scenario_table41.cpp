// table-4-1: the processing-time and time-delay experiments of thesis §4.5.2–4.5.3 (Fig. 4.21 test
// plan, Table 4.1, Figs. 4.22–4.31) on the real DensoLink driver against MockDenso, on a lockstep
// clock (the link and the robot are all that these experiments measure, so the scenario drives the
// pair directly, as tests/drivers_denso/rig.hpp does, instead of the whole SimWorld).
//
// The operator's cursor moves the virtual robot through the six points of the test plan in joint
// space at a constant fraction of the robot's maximum joint speeds (between the 25 % and 50 % teach-
// pendant overrides, so that at 25 % the real robot falls behind, as in the thesis). Eight runs:
// {open loop, closed loop} × {25 %, 50 %} × {115,200, 38,400 baud}.
//  * open loop (§4.5.3.1): the virtual robot follows the cursor freely, a $J streams every period,
//    the robot's command buffer (deep, as the thesis's "1 minute" buffer) executes them in order;
//  * closed loop (§4.5.3.2): after every $S the virtual robot is re-seated on the measured joints
//    and advanced toward the cursor by at most what it could move in that cycle.
// Pass: every run's mean cycle within 10 % of the wire-time + response-time figure; at 25 % in open
// loop the delay grows from point to point (the buffer fills), with the buffer depth growing too.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>
#include <utility>

#include "scenario_common.hpp"
#include "vf2/hil/scenario.hpp"
#include "vf2/drivers/denso/denso_link.hpp"
#include "vf2/hal/byte_stream.hpp"
#include "vf2/mocks/mock_denso.hpp"

namespace vf2::hil {
namespace {

using hal::ArmJoints;
using hal::Nanoseconds;
constexpr double kDegRad = 3.14159265358979323846 / 180.0;
constexpr Nanoseconds kStep = 20'000;              // 20 µs lockstep: far finer than the 10 % criterion
constexpr Nanoseconds kCsvEvery = 10'000'000;      // one telemetry row per 10 ms
constexpr double kVirtualSpeedFraction = 0.35;     // the operator's pace, of the robot's max joint speed
// "Reached a point": the time of closest approach (largest joint distance to the point), taken once the
// robot came within kPassNearDeg and then moved kPassAwayDeg further away again — streamed samples and
// the re-seated virtual robot cut the corners slightly, so "exactly at the point" is not a usable test.
constexpr double kPassNearDeg = 2.0;
constexpr double kPassAwayDeg = 0.5;
constexpr double kFinalTolDeg = 0.05;
constexpr double kOperatorLeadDeg = 1.0;              // the last point: where both come to rest

// Fig. 4.21's points 1–6 (the thesis gives them as marks on the mock-up, not as numbers): a path
// around the lower flange and web of the I-beam, in joint space (deg), J1 sweeping ±30°.
constexpr std::array<std::array<double, 6>, 6> kPlanDeg = {{
    {0, 10, 60, 0, 20, 0},
    {-30, 15, 55, 0, 20, 10},
    {-30, 30, 40, 0, 25, 10},
    {30, 30, 40, 0, 25, -10},
    {30, 15, 55, 0, 20, -10},
    {0, 10, 60, 0, 20, 0},
}};

ArmJoints plan_point(std::size_t k) {
  ArmJoints q{};
  for (std::size_t j = 0; j < 6; ++j) q[j] = kPlanDeg[k][j] * kDegRad;
  return q;
}

// The cursor (the virtual robot's goal) as a function of time: linear segments between the points,
// each taking as long as its slowest joint needs at kVirtualSpeedFraction of that joint's max speed.
struct CursorPlan {
  std::array<double, 6> start_s{};  // arrival time at point k
  explicit CursorPlan(const ArmJoints& vmax) {
    start_s[0] = 0.3;  // the link's first exchanges settle before the operator moves
    for (std::size_t k = 1; k < 6; ++k) {
      double seg = 0;
      for (std::size_t j = 0; j < 6; ++j)
        seg = std::max(seg, std::abs(plan_point(k)[j] - plan_point(k - 1)[j]) / (kVirtualSpeedFraction * vmax[j]));
      start_s[k] = start_s[k - 1] + seg;
    }
  }
  [[nodiscard]] ArmJoints at(double t) const {
    if (t <= start_s[0]) return plan_point(0);
    for (std::size_t k = 1; k < 6; ++k) {
      if (t < start_s[k]) {
        const double f = (t - start_s[k - 1]) / (start_s[k] - start_s[k - 1]);
        ArmJoints q{};
        for (std::size_t j = 0; j < 6; ++j) q[j] = plan_point(k - 1)[j] + f * (plan_point(k)[j] - plan_point(k - 1)[j]);
        return q;
      }
    }
    return plan_point(5);
  }
};

double distance_deg(const ArmJoints& a, const ArmJoints& b) {
  double d = 0;
  for (std::size_t j = 0; j < 6; ++j) d = std::max(d, std::abs(a[j] - b[j]));
  return d / kDegRad;
}

// Follows one robot through the plan's points in order, recording when it passed each.
struct PassageTracker {
  std::size_t next = 1;  // point 1 is where both robots start
  double best_deg = 1e9, best_t = -1;
  std::size_t best_queued = 0;
  std::array<double, 6> reach_s{0, -1, -1, -1, -1, -1};
  std::array<std::size_t, 6> queued{};
  void update(const ArmJoints& q, double t, std::size_t queued_now) {
    if (next >= 6) return;
    const double d = distance_deg(q, plan_point(next));
    if (d < best_deg) {
      best_deg = d;
      best_t = t;
      best_queued = queued_now;
    } else if (best_deg < kPassNearDeg && d > best_deg + kPassAwayDeg && next < 5) {
      lock();
    }
    if (next == 5 && best_deg < kFinalTolDeg) lock();
  }
  void lock() {
    reach_s[next] = best_t;
    queued[next] = best_queued;
    ++next;
    best_deg = 1e9;
    best_t = -1;
  }
};

struct RunSpec {
  config::RobotLinkMode mode;
  double override_fraction;
  std::uint32_t baud;
};

struct RunResult {
  RunSpec spec{};
  double expected_ms = 0;
  double mean_ms = 0, max_ms = 0;
  std::uint64_t cycles = 0;
  std::array<double, 6> virt_reach_s{}, real_reach_s{};  // -1 = never
  std::array<double, 6> delay_s{};
  std::size_t max_queued = 0;
  std::array<std::size_t, 6> queued_at_point{};  // queued targets when the virtual robot reached point k
  std::uint64_t send_overruns = 0, reply_timeouts = 0, parse_errors = 0, overwrites = 0;
  double simulated_s = 0;
  std::uint64_t steps = 0;
  std::uint64_t csv_rows = 0;  // rows this run wrote to telemetry.csv
};

const char* mode_name(config::RobotLinkMode m) { return m == config::RobotLinkMode::OpenLoop ? "open" : "closed"; }
std::string run_label(const RunSpec& s) {
  return std::string(mode_name(s.mode)) + "-" + std::to_string(static_cast<int>(s.override_fraction * 100 + 0.5)) +
         "pct-" + std::to_string(s.baud);
}

// `robot_response`: the mock robot controller's response time; the link expects the configured 2.7 ms
// (RobotLinkConfig::response_time_s) whatever the mock does — the negative control makes the mock slower.
RunResult run_one(const RunSpec& spec, std::FILE* csv, hal::Nanoseconds robot_response) {
  RunResult r;
  r.spec = spec;
  r.virt_reach_s.fill(-1);
  r.real_reach_s.fill(-1);
  mocks::MockDensoConfig mc;
  mc.baud = spec.baud;
  // Open loop: "large enough to store the joint angle commands for a 1 minute period" (§4.5.3.1);
  // closed loop: each $J replaces the one being executed (the robot program moves to the newest target).
  mc.buffer_depth = spec.mode == config::RobotLinkMode::OpenLoop ? 8192 : 1;
  mc.initial_q = plan_point(0);
  mc.response_time = robot_response;
  config::RobotLinkConfig lc;
  lc.port = "memory";
  lc.baud = spec.baud;
  lc.mode = spec.mode;
  // Open loop: one $J per period, a little above its wire + response time (the thesis's 17.5 ms at
  // 115,200 baud included 8.8 ms of computation); closed loop: back to back.
  lc.period_s = spec.mode == config::RobotLinkMode::OpenLoop ? (spec.baud >= 115'200 ? 0.020 : 0.025) : 0.001;
  lc.heartbeat_period_s = 0.0;  // pure streaming in open loop, as in the thesis
  lc.speed_override = spec.override_fraction;

  hal::MemoryBytePipe pipe;
  mocks::MockDenso robot(pipe.device(), mc);
  drivers::denso::DensoLink link(pipe.host(), lc);
  (void)pipe.device().open();
  r.expected_ms = static_cast<double>(link.expected_cycle()) * 1e-6;
  const CursorPlan plan(mc.max_speed);

  ArmJoints virt = plan_point(0);
  if (link.activate(0) != hal::LinkResult::Ok) return r;
  (void)link.set_target(virt);
  const std::string label = run_label(spec);
  const Nanoseconds limit = static_cast<Nanoseconds>((plan.start_s[5] * 2.5 + 2.0) * 1e9);
  Nanoseconds now = 0, last_fb_at = 0, next_csv = 0;
  std::uint64_t seen_fb = 0;
  std::uint32_t seen_cmd = 0;
  bool first_cmd = true;
  double sum_ms = 0;
  PassageTracker virt_pass, real_pass;
  double tau = 0;  // the operator's progress along the plan, s
  while (now < limit) {
    now += kStep;
    const double t = static_cast<double>(now) * 1e-9;
    // The operator watches the robot: the cursor runs ahead along the plan only while the virtual
    // robot is within kOperatorLeadDeg of it (in open loop the virtual robot IS the cursor).
    if (distance_deg(virt, plan.at(tau)) < kOperatorLeadDeg) tau += static_cast<double>(kStep) * 1e-9;
    const ArmJoints cursor = plan.at(tau);
    if (spec.mode == config::RobotLinkMode::OpenLoop) {
      virt = cursor;
      (void)link.set_target(virt);
    }
    link.poll(now);
    robot.step(now);
    const auto& fb = link.feedback();
    if (spec.mode == config::RobotLinkMode::ClosedLoop && fb.count != seen_fb) {
      seen_fb = fb.count;
      // Re-seat on the measured pose (§4.5.3.2), then one controller step toward the cursor.
      const double dt = static_cast<double>(now - last_fb_at) * 1e-9;
      last_fb_at = now;
      for (std::size_t j = 0; j < 6; ++j) {
        const double step = kVirtualSpeedFraction * mc.max_speed[j] * dt;
        virt[j] = fb.q[j] + std::clamp(cursor[j] - fb.q[j], -step, step);
      }
      (void)link.set_target(virt);
      if (seen_fb > 1) {  // the first exchange also carried the $V
        const double c = static_cast<double>(fb.cycle_time) * 1e-6;
        sum_ms += c;
        r.max_ms = std::max(r.max_ms, c);
        ++r.cycles;
      }
    }
    if (spec.mode == config::RobotLinkMode::OpenLoop && robot.last_command().seq != seen_cmd) {
      seen_cmd = robot.last_command().seq;
      if (!first_cmd) {  // the first $J queued behind the $V on the line
        const double c = static_cast<double>(robot.last_command().accepted - robot.last_command().first_byte_seen) * 1e-6;
        sum_ms += c;
        r.max_ms = std::max(r.max_ms, c);
        ++r.cycles;
      }
      first_cmd = false;
    }
    r.max_queued = std::max(r.max_queued, robot.queued_targets());
    virt_pass.update(virt, t, robot.queued_targets());
    if (real_pass.next < virt_pass.next) real_pass.update(robot.q(), t, robot.queued_targets());
    if (now >= next_csv) {
      next_csv += kCsvEvery;
      std::fprintf(csv, "%s,%lld", label.c_str(), static_cast<long long>(now));
      for (double v : virt) std::fprintf(csv, ",%.6f", v / kDegRad);
      for (double v : robot.q()) std::fprintf(csv, ",%.6f", v / kDegRad);
      std::fprintf(csv, ",%zu\n", robot.queued_targets());
      ++r.csv_rows;
    }
    if (real_pass.next == 6 && t > real_pass.reach_s[5] + 0.3) break;
  }
  r.virt_reach_s = virt_pass.reach_s;
  r.real_reach_s = real_pass.reach_s;
  r.queued_at_point = virt_pass.queued;
  r.simulated_s = static_cast<double>(now) * 1e-9;
  r.steps = static_cast<std::uint64_t>(now / kStep);
  r.mean_ms = r.cycles ? sum_ms / static_cast<double>(r.cycles) : 0.0;
  for (std::size_t k = 0; k < 6; ++k)
    r.delay_s[k] = (r.virt_reach_s[k] >= 0 && r.real_reach_s[k] >= 0) ? r.real_reach_s[k] - r.virt_reach_s[k] : -1;
  r.send_overruns = link.counters().send_overruns;
  r.reply_timeouts = link.counters().reply_timeouts;
  r.parse_errors = robot.stats().parse_errors;
  r.overwrites = robot.stats().buffer_overwrites;
  return r;
}

// Table 4.1 (t_op, t_cl; computation included) and the §4.5.3 delays, by mode and speed.
const char* thesis_cycle(const RunSpec& s) {
  const bool ol = s.mode == config::RobotLinkMode::OpenLoop;
  if (s.baud != 115'200) return "—";
  if (s.override_fraction < 0.3) return ol ? "17 ms" : "24 ms";
  return ol ? "18 ms" : "23 ms";
}
const char* thesis_delay(const RunSpec& s) {
  const bool ol = s.mode == config::RobotLinkMode::OpenLoop;
  if (s.baud != 115'200) return "—";
  if (s.override_fraction < 0.3) return ol ? "grows (buffering, Fig. 4.23)" : "167 ms";
  return ol ? "≈ 0.95 s, stable" : "16 ms";
}

}  // namespace

ScenarioSummary run_table_4_1(const ScenarioOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  ScenarioSummary sum;
  sum.name = "table-4-1";
  // Negative control: the mock robot controller answers in 3 × 2.7 ms while the link (and so the
  // criterion's limit) still expects 2.7 ms — the closed-loop cycles must then miss their 10 % band.
  const bool slow_robot = negative_control(opt, sum) == "slow-robot-controller";
  const hal::Nanoseconds robot_response = mocks::MockDensoConfig{}.response_time * (slow_robot ? 3 : 1);
  std::filesystem::create_directories(opt.out_dir);
  sum.telemetry_csv = (std::filesystem::path(opt.out_dir) / "telemetry.csv").string();
  sum.summary_json = (std::filesystem::path(opt.out_dir) / "summary.json").string();
  std::FILE* csv = std::fopen(sum.telemetry_csv.c_str(), "w");
  if (csv == nullptr) throw std::runtime_error("table-4-1: cannot write " + sum.telemetry_csv);
  std::fprintf(csv, "run,time_ns");
  for (int j = 1; j <= 6; ++j) std::fprintf(csv, ",q_command_%d_deg", j);
  for (int j = 1; j <= 6; ++j) std::fprintf(csv, ",q_%d_deg", j);
  std::fprintf(csv, ",robot_queued_targets\n");

  std::vector<RunResult> results;
  for (std::uint32_t baud : {115'200u, 38'400u})
    for (auto mode : {config::RobotLinkMode::OpenLoop, config::RobotLinkMode::ClosedLoop})
      for (double ov : {0.25, 0.50}) results.push_back(run_one({mode, ov, baud}, csv, robot_response));
  const bool csv_ok = std::fclose(csv) == 0;
  if (!csv_ok) sum.failures.push_back("telemetry.csv could not be written");

  sum.tick_s = static_cast<double>(kStep) * 1e-9;  // the link's lockstep: 20 µs, not the 1 ms control period
  sum.runs = static_cast<std::uint32_t>(results.size());
  for (const auto& r : results) {
    const std::string label = run_label(r.spec);
    sum.ticks += r.steps;
    sum.simulated_s += r.simulated_s;
    sum.telemetry_records += r.csv_rows;
    if (r.cycles < 10) sum.failures.push_back(label + ": fewer than 10 cycles measured");
    if (std::abs(r.mean_ms - r.expected_ms) > 0.10 * r.expected_ms)
      sum.failures.push_back(label + ": mean cycle " + std::to_string(r.mean_ms) + " ms not within 10 % of " +
                             std::to_string(r.expected_ms) + " ms");
    for (std::size_t k = 1; k < 6; ++k)
      if (r.delay_s[k] < 0) sum.failures.push_back(label + ": point " + std::to_string(k + 1) + " not reached");
    // (closed loop: a $J replacing the one in progress is how the depth-1 buffer works, not an error)
    const bool lost_commands = r.spec.mode == config::RobotLinkMode::OpenLoop && r.overwrites > 0;
    if (r.parse_errors || r.reply_timeouts || r.send_overruns || lost_commands)
      sum.failures.push_back(label + ": link errors (parse/timeouts/overruns/overwrites)");
    // The thesis's open-loop observation at 25 %: the delay grows as the buffer fills.
    if (r.spec.mode == config::RobotLinkMode::OpenLoop && r.spec.override_fraction < 0.3) {
      bool grows = true;
      for (std::size_t k = 2; k < 6; ++k) grows = grows && r.delay_s[k] > r.delay_s[k - 1];
      if (!grows) sum.failures.push_back(label + ": open-loop delay does not grow from point to point");
      if (!(r.queued_at_point[5] > r.queued_at_point[1]))
        sum.failures.push_back(label + ": the robot's command buffer did not grow");
    }
    // The figures of the report's tables in summary.json (the README is written from them).
    sum.figures.emplace_back(label + ".cycle_mean_ms", r.cycles > 0 ? r.mean_ms : std::nan(""));
    sum.figures.emplace_back(label + ".cycle_limit_ms", r.expected_ms);
    for (std::size_t k = 1; k < 6; ++k)
      sum.figures.emplace_back(label + ".delay_p" + std::to_string(k + 1) + "_s", r.delay_s[k] < 0 ? std::nan("") : r.delay_s[k]);
    sum.figures.emplace_back(label + ".buffer_p2", static_cast<double>(r.queued_at_point[1]));
    sum.figures.emplace_back(label + ".buffer_p6", static_cast<double>(r.queued_at_point[5]));
  }

  // report.md: ours beside Table 4.1 and §4.5.3.
  std::FILE* md = open_report(opt, sum);
  if (md != nullptr) {
    std::fprintf(md,
                 "# table-4-1 — processing time and time delay (thesis §4.5.2–4.5.3, Table 4.1, Figs. 4.21–4.31)\n\n"
                 "DensoLink ↔ MockDenso (response time 2.7 ms, command buffer 8192) on a lockstep clock (20 µs). "
                 "The virtual robot runs the six points of the Fig. 4.21 plan at %.0f %% of the robot's maximum joint "
                 "speeds. Open loop streams one $J every 20 ms (115,200 baud) / 25 ms (38,400 baud); closed loop "
                 "runs $J+$Q → $S back to back and re-seats the virtual robot on every $S.\n\n"
                 "Our cycle is the link only (the thesis's t_op/t_cl also include its 8.8 ms of computation; our "
                 "controller step is microseconds, see vf2bench).\n\n"
                 "| run | mode | speed | baud | our mean cycle | our max | wire + response limit | within 10 %% | "
                 "thesis Table 4.1 |\n|---|---|---|---|---|---|---|---|---|\n",
                 kVirtualSpeedFraction * 100);
    for (const auto& r : results)
      std::fprintf(md, "| %s | %s loop | %.0f %% | %u | %.2f ms | %.2f ms | %.2f ms | %s | %s |\n",
                   run_label(r.spec).c_str(), mode_name(r.spec.mode), r.spec.override_fraction * 100, r.spec.baud,
                   r.mean_ms, r.max_ms, r.expected_ms,
                   std::abs(r.mean_ms - r.expected_ms) <= 0.10 * r.expected_ms ? "yes" : "NO", thesis_cycle(r.spec));
    std::fprintf(md,
                 "\n## Time delay (real robot reaches a point − virtual robot reached it)\n\n"
                 "| run | P2 | P3 | P4 | P5 | P6 | buffer at P2 → P6 | thesis §4.5.3 |\n|---|---|---|---|---|---|---|---|\n");
    for (const auto& r : results) {
      std::fprintf(md, "| %s |", run_label(r.spec).c_str());
      for (std::size_t k = 1; k < 6; ++k) std::fprintf(md, " %.3f s |", r.delay_s[k]);
      std::fprintf(md, " %zu → %zu | %s |\n", r.queued_at_point[1], r.queued_at_point[5], thesis_delay(r.spec));
    }
    std::fprintf(md,
                 "\nPass criteria: every run's mean cycle within 10 %% of wire time + response time; open loop at "
                 "25 %%: the delay grows from point to point and the command buffer fills. Result: **%s**.\n\n"
                 "Plots (when python3-matplotlib is installed): joints_<run>.png (Fig. 4.22/4.25/4.28 style: dashed "
                 "virtual, solid actual), delay_<run>.png (Fig. 4.23/4.26 style).\n",
                 sum.failures.empty() ? "PASSED" : "FAILED");
  }
  for (const auto& r : results)
    std::printf("  %-22s cycle %6.2f ms (limit %6.2f)  delays P2..P6: %.3f %.3f %.3f %.3f %.3f s  buffer %zu→%zu\n",
                run_label(r.spec).c_str(), r.mean_ms, r.expected_ms, r.delay_s[1], r.delay_s[2], r.delay_s[3],
                r.delay_s[4], r.delay_s[5], r.queued_at_point[1], r.queued_at_point[5]);

  sum.final_state = "n/a (link only)";
  return finish_scenario(std::move(sum), wall_start, md);
}

}  // namespace vf2::hil
