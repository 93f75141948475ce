// vf2bench link: the robot-link cycle (thesis §4.5.2, Table 4.1) of the real DensoLink driver against
// MockDenso (2.7 ms response time), in open loop and closed loop at 115,200 and 38,400 baud, measured
// against its wire time + response time limit, three ways:
//
//  * lockstep — DensoLink ↔ MockDenso over a MemoryBytePipe on a simulated clock in 20 µs steps (as
//    the table-4-1 HIL scenario): deterministic, what the protocol and the driver's scheduling give
//    with an ideal host;
//  * realtime — DensoLink on the slave of a real pseudo-terminal (termios backend) polled at 1 kHz
//    from its own thread (the control task's rate), MockDenso on the master in another thread,
//    CLOCK_MONOTONIC: what this machine's scheduling and the 1 ms poll add;
//  * cpu — Google Benchmark of the host's work per cycle: encoding $J (+ $Q), decoding the $S, and a
//    whole DensoLink closed-loop cycle against a scripted robot (no line model, no waiting).
//
// Cycle definitions: closed loop, the link's own request → reply time (the $J+$Q written → the $S that
// answers the $Q parsed), as table-4-1. Open loop in lockstep, the robot's (as table-4-1): the $J's
// first byte read → the $J taken into the command buffer; in real time, end to end: the host's poll
// that wrote the $J → the robot taking it into its buffer (pty transfer and the mock's wake-up
// included; the robot-side figure is reported beside it, it is the mock's line model). Limits:
// hal::line::closed_loop_exchange_time / open_loop_command_time (what DensoLink::expected_cycle says).
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <pty.h>
#include <sched.h>
#include <sys/poll.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bench_gbench.hpp"
#include "bench_registry.hpp"
#include "bench_stats.hpp"
#include "vf2/drivers/denso/denso_link.hpp"
#include "vf2/drivers/serial/termios_stream.hpp"
#include "vf2/hal/byte_stream.hpp"
#include "vf2/hal/line_protocol.hpp"
#include "vf2/mocks/mock_denso.hpp"
#include "vf2/rtos/monotonic_clock.hpp"
#include "vf2/tools/cli_main.hpp"

namespace {

using vf2::config::RobotLinkMode;
using vf2::hal::ArmJoints;
using vf2::hal::Nanoseconds;
namespace line = vf2::hal::line;

constexpr Nanoseconds kResponseTime = 2'700'000;  // thesis §4.5.2
constexpr Nanoseconds kLockstepStep = 20'000;     // as the table-4-1 scenario
constexpr double kWithin = 1.10;                  // table-4-1's criterion: mean within 10 % of the limit

struct LinkCase {
  RobotLinkMode mode;
  std::uint32_t baud;
};
constexpr LinkCase kCases[] = {{RobotLinkMode::OpenLoop, 115'200},
                               {RobotLinkMode::ClosedLoop, 115'200},
                               {RobotLinkMode::OpenLoop, 38'400},
                               {RobotLinkMode::ClosedLoop, 38'400}};

const char* mode_name(RobotLinkMode m) { return m == RobotLinkMode::OpenLoop ? "open_loop" : "closed_loop"; }
std::string case_label(const LinkCase& c) { return std::string(mode_name(c.mode)) + "_" + std::to_string(c.baud); }

// Open loop streams one $J a period a little above its wire + response time (as table-4-1: 20 ms at
// 115,200 baud, 25 ms at 38,400, where a $J alone needs 17.2 ms + 2.7 ms); closed loop back to back.
vf2::config::RobotLinkConfig link_config(const LinkCase& c, const std::string& port) {
  vf2::config::RobotLinkConfig lc;
  lc.port = port;
  lc.baud = c.baud;
  lc.mode = c.mode;
  lc.period_s = c.mode == RobotLinkMode::OpenLoop ? (c.baud >= 115'200 ? 0.020 : 0.025) : 0.001;
  lc.response_time_s = static_cast<double>(kResponseTime) * 1e-9;
  lc.heartbeat_period_s = 0.0;  // pure streaming in open loop, as the thesis
  lc.speed_override = 0.5;
  return lc;
}

vf2::mocks::MockDensoConfig mock_config(const LinkCase& c) {
  vf2::mocks::MockDensoConfig mc;
  mc.baud = c.baud;
  mc.response_time = kResponseTime;
  // Open loop: a deep buffer (the thesis's "1 minute"); closed loop: the newest $J replaces the last.
  mc.buffer_depth = c.mode == RobotLinkMode::OpenLoop ? 8192 : 1;
  return mc;
}

// A slow sweep of J1/J2 so every $J carries new numbers (±10°, one period per 4 s).
ArmJoints target_at(Nanoseconds t) {
  const double s = static_cast<double>(t) * 1e-9;
  const double a = 10.0 * 3.14159265358979323846 / 180.0;
  return {a * std::sin(1.5707963267948966 * s), 0.5 * a * std::cos(1.5707963267948966 * s), 0.3, 0.0, 0.2, 0.0};
}

double ms(Nanoseconds ns) { return static_cast<double>(ns) * 1e-6; }

struct CycleRun {
  LinkCase link_case{};
  double limit_ms = 0;
  std::vector<double> cycles_ms;   // one per measured cycle
  std::vector<double> interval_ms;  // open loop: between successive $J first bytes at the robot
  std::vector<double> robot_side_ms;  // realtime open loop: the robot's first byte → accepted
  double wall_s = 0;               // the run's wall time
  double simulated_s = 0;          // lockstep only
  std::uint64_t reply_timeouts = 0, send_overruns = 0, parse_errors = 0, checksum_errors = 0;
  std::string sched;               // realtime: what the threads ran with
  std::string error;               // when the run could not be made
};

// ---- lockstep ---------------------------------------------------------------------------------------
CycleRun run_lockstep(const LinkCase& c, std::size_t cycles) {
  CycleRun r;
  r.link_case = c;
  const auto wall0 = std::chrono::steady_clock::now();
  vf2::hal::MemoryBytePipe pipe;
  vf2::mocks::MockDenso robot(pipe.device(), mock_config(c));
  vf2::drivers::denso::DensoLink link(pipe.host(), link_config(c, "memory"));
  (void)pipe.device().open();
  r.limit_ms = ms(link.expected_cycle());
  if (link.activate(0) != vf2::hal::LinkResult::Ok) {
    r.error = "the memory pipe did not open";
    return r;
  }
  r.cycles_ms.reserve(cycles);
  Nanoseconds now = 0;
  std::uint64_t seen_fb = 0;
  std::uint32_t seen_cmd = 0;
  Nanoseconds last_first_byte = -1;
  // Generous: every cycle of this run fits 3× over (a broken link ends the run, never hangs it).
  const Nanoseconds give_up = static_cast<Nanoseconds>(cycles + 4) * 3 * (link.expected_cycle() + 25'000'000);
  while (r.cycles_ms.size() < cycles && now < give_up) {
    now += kLockstepStep;
    (void)link.set_target(target_at(now));
    link.poll(now);
    robot.step(now);
    const auto& fb = link.feedback();
    if (c.mode == RobotLinkMode::ClosedLoop && fb.count != seen_fb) {
      seen_fb = fb.count;
      if (seen_fb > 1) r.cycles_ms.push_back(ms(fb.cycle_time));  // the first exchange also carried the $V
    }
    const auto& cmd = robot.last_command();
    if (c.mode == RobotLinkMode::OpenLoop && cmd.seq != seen_cmd) {
      if (seen_cmd != 0) {  // the first $J queued behind the $V on the line
        r.cycles_ms.push_back(ms(cmd.accepted - cmd.first_byte_seen));
        r.interval_ms.push_back(ms(cmd.first_byte_seen - last_first_byte));
      }
      seen_cmd = cmd.seq;
      last_first_byte = cmd.first_byte_seen;
    }
  }
  r.simulated_s = static_cast<double>(now) * 1e-9;
  r.reply_timeouts = link.counters().reply_timeouts;
  r.send_overruns = link.counters().send_overruns;
  r.checksum_errors = link.counters().checksum_errors;
  r.parse_errors = robot.stats().parse_errors;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (r.cycles_ms.size() < cycles) r.error = "only " + std::to_string(r.cycles_ms.size()) + " cycles completed";
  return r;
}

// ---- realtime over a pty ----------------------------------------------------------------------------
// SCHED_FIFO for the calling thread when permitted; returns what it runs with.
std::string try_fifo(int priority) {
  sched_param sp{};
  sp.sched_priority = priority;
  if (priority > 0 && pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0)
    return "SCHED_FIFO " + std::to_string(priority);
  return "SCHED_OTHER";
}

struct RealtimeOptions {
  Nanoseconds poll_period = 1'000'000;  // the control task's 1 kHz
  int host_priority = 80;               // the control task's priority (rtos_port); 0 = SCHED_OTHER
  int mock_priority = 70;               // the simulated controller, below the host
};

CycleRun run_realtime(const LinkCase& c, std::size_t cycles, const RealtimeOptions& opt) {
  CycleRun r;
  r.link_case = c;
  int master = -1, slave = -1;
  termios raw{};
  ::cfmakeraw(&raw);  // raw from the start: no echo, no CR→NL translation on either side
  char name[128] = {};
  if (::openpty(&master, &slave, name, &raw, nullptr) != 0) {
    r.error = std::string("openpty failed: ") + std::strerror(errno);
    return r;
  }
  const auto lc = link_config(c, name);
  auto mock_stream = vf2::drivers::serial::TermiosStream::adopt(master, "pty master");
  vf2::drivers::serial::TermiosStream host_stream(lc.port, lc.baud);
  vf2::mocks::MockDenso robot(*mock_stream, mock_config(c));
  vf2::drivers::denso::DensoLink link(host_stream, lc);
  r.limit_ms = ms(link.expected_cycle());
  r.cycles_ms.reserve(cycles);
  r.interval_ms.reserve(cycles);

  std::atomic<bool> stop{false};
  std::string mock_sched;
  // Open loop, end to end: frame k of the link carries sequence number k (the $V is 1, then one $J per
  // period, no $Q with the heartbeat off), so the host's write time of seq s and the robot's
  // acceptance of seq s pair up. Each thread writes only its own array; they are read after join.
  const std::size_t slots = cycles + 16;
  std::vector<Nanoseconds> sent_at(slots, -1), accepted_at(slots, -1);
  std::vector<double> robot_side_ms;  // the mock's own first byte → accepted (the line model)
  robot_side_ms.reserve(slots);
  // The mock's thread: waits ≤ 100 µs for input, reads the clock right after (bytes are stamped close
  // to their arrival; the line model starts from the stamp), records each $J's timing itself (the
  // MockDenso is touched only by this thread until it is joined).
  std::thread mock_thread([&] {
    mock_sched = try_fifo(opt.mock_priority);
    std::uint32_t seen_cmd = 0;
    Nanoseconds last_first_byte = -1;
    while (!stop.load(std::memory_order_relaxed)) {
      pollfd p{mock_stream->fd(), POLLIN, 0};
      const timespec wait{0, 100'000};
      (void)::ppoll(&p, 1, &wait, nullptr);
      robot.step(vf2::rtos::monotonic_now());
      const auto& cmd = robot.last_command();
      if (c.mode == RobotLinkMode::OpenLoop && cmd.seq != seen_cmd) {
        if (cmd.seq < slots) accepted_at[cmd.seq] = cmd.accepted;
        if (seen_cmd != 0 && robot_side_ms.size() < slots) {
          robot_side_ms.push_back(ms(cmd.accepted - cmd.first_byte_seen));
          r.interval_ms.push_back(ms(cmd.first_byte_seen - last_first_byte));
        }
        seen_cmd = cmd.seq;
        last_first_byte = cmd.first_byte_seen;
      }
    }
  });

  std::string host_sched;
  const auto wall0 = std::chrono::steady_clock::now();
  std::thread host_thread([&] {
    host_sched = try_fifo(opt.host_priority);
    Nanoseconds now = vf2::rtos::monotonic_now();
    if (link.activate(now) != vf2::hal::LinkResult::Ok) {
      r.error = "cannot open " + lc.port;
      return;
    }
    const Nanoseconds give_up =
        now + static_cast<Nanoseconds>(cycles + 4) * 3 * (link.expected_cycle() + 25'000'000);
    std::vector<double> closed;  // host side: only this thread writes it
    closed.reserve(cycles);
    std::uint64_t seen_fb = 0;
    std::uint64_t frames_seen = 0;
    Nanoseconds next = now;
    for (;;) {
      now = vf2::rtos::monotonic_now();
      (void)link.set_target(target_at(now));
      link.poll(now);
      for (; frames_seen < link.counters().frames_sent; ++frames_seen)
        if (frames_seen + 1 < slots) sent_at[frames_seen + 1] = now;  // frame k = seq k, written in this poll
      const auto& fb = link.feedback();
      if (c.mode == RobotLinkMode::ClosedLoop && fb.count != seen_fb) {
        seen_fb = fb.count;
        if (seen_fb > 2) closed.push_back(ms(fb.cycle_time));  // the first exchanges also carry the $V
      }
      const std::size_t done = c.mode == RobotLinkMode::ClosedLoop ? closed.size() : link.counters().frames_sent;
      if (done >= cycles + (c.mode == RobotLinkMode::OpenLoop ? 3 : 0) || now > give_up) break;
      next += opt.poll_period;
      if (next < now) next = now;  // late: no burst of catch-up polls
      vf2::rtos::sleep_until(next);
    }
    // Let the last $J reach the robot before the line is closed.
    vf2::rtos::sleep_until(vf2::rtos::monotonic_now() + link.expected_cycle() + 5'000'000);
    r.reply_timeouts = link.counters().reply_timeouts;
    r.send_overruns = link.counters().send_overruns;
    r.checksum_errors = link.counters().checksum_errors;
    link.deactivate(vf2::rtos::monotonic_now());
    if (c.mode == RobotLinkMode::ClosedLoop) r.cycles_ms = std::move(closed);
  });
  host_thread.join();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  stop = true;
  mock_thread.join();
  r.parse_errors = robot.stats().parse_errors;
  ::close(slave);
  if (c.mode == RobotLinkMode::OpenLoop) {
    // From seq 3: the first $J (seq 2) queued behind the $V on the line.
    for (std::size_t seq = 3; seq < slots && r.cycles_ms.size() < cycles; ++seq)
      if (sent_at[seq] >= 0 && accepted_at[seq] >= 0) r.cycles_ms.push_back(ms(accepted_at[seq] - sent_at[seq]));
    r.robot_side_ms = std::move(robot_side_ms);
  }
  r.sched = "host " + host_sched + ", poll " + std::to_string(opt.poll_period / 1000) + " us; mock " + mock_sched;
  if (r.error.empty() && r.cycles_ms.size() < cycles / 2)
    r.error = "only " + std::to_string(r.cycles_ms.size()) + " cycles completed";
  return r;
}

vf2bench::Json run_json(const CycleRun& r) {
  vf2bench::Json j{{"mode", mode_name(r.link_case.mode)}, {"baud", r.link_case.baud}, {"limit_ms", r.limit_ms}};
  if (!r.error.empty()) j["error"] = r.error;
  const vf2bench::Distribution d = vf2bench::distribution(r.cycles_ms);
  j["cycle"] = vf2bench::to_json(d, "ms");
  j["ratio_mean_to_limit"] = r.limit_ms > 0 ? d.mean / r.limit_ms : 0.0;
  j["ratio_p50_to_limit"] = r.limit_ms > 0 ? d.p50 / r.limit_ms : 0.0;
  j["ratio_p99_to_limit"] = r.limit_ms > 0 ? d.p99 / r.limit_ms : 0.0;
  if (!r.interval_ms.empty()) j["command_interval"] = vf2bench::to_json(vf2bench::distribution(r.interval_ms), "ms");
  if (!r.robot_side_ms.empty())
    j["robot_side_cycle"] = vf2bench::to_json(vf2bench::distribution(r.robot_side_ms), "ms");
  j["reply_timeouts"] = r.reply_timeouts;
  j["send_overruns"] = r.send_overruns;
  j["checksum_errors"] = r.checksum_errors;
  j["robot_parse_errors"] = r.parse_errors;
  j["wall_s"] = r.wall_s;
  if (r.simulated_s > 0) j["simulated_s"] = r.simulated_s;
  if (!r.sched.empty()) j["sched"] = r.sched;
  return j;
}

std::string run_line(const char* kind, const CycleRun& r) {
  const vf2bench::Distribution d = vf2bench::distribution(r.cycles_ms);
  std::string line = vf2bench::format(
      "%-8s %-11s %6u baud: cycle mean %7.3f  p50 %7.3f  p99 %7.3f  max %7.3f ms  limit %7.3f ms  mean/limit %.4f  "
      "(%zu cycles)",
      kind, mode_name(r.link_case.mode), r.link_case.baud, d.mean, d.p50, d.p99, d.max, r.limit_ms,
      r.limit_ms > 0 ? d.mean / r.limit_ms : 0.0, d.n);
  if (r.reply_timeouts || r.send_overruns || r.parse_errors || r.checksum_errors)
    line += vf2bench::format("  [timeouts %llu, overruns %llu, parse errors %llu, checksum %llu]",
                             static_cast<unsigned long long>(r.reply_timeouts),
                             static_cast<unsigned long long>(r.send_overruns),
                             static_cast<unsigned long long>(r.parse_errors),
                             static_cast<unsigned long long>(r.checksum_errors));
  if (!r.error.empty()) line += "  ERROR: " + r.error;
  return line;
}

// ---- CPU cost per cycle (Google Benchmark) -----------------------------------------------------------
line::JointsMilliDeg sample_mdeg(std::uint32_t k) {
  line::JointsMilliDeg q{};
  for (std::size_t j = 0; j < q.size(); ++j)
    q[j] = static_cast<std::int32_t>((k * 7919u + static_cast<std::uint32_t>(j) * 104'729u) % 340'000u) - 170'000;
  return q;
}

// Host side of one open-loop cycle: format the $J.
void BM_Link_EncodeJoint(benchmark::State& st) {
  line::FrameBuffer buf{};
  std::uint32_t seq = 0;
  for (auto _ : st) {
    seq = line::next_seq(seq);
    const std::size_t n = line::format_joint(buf, seq, sample_mdeg(seq));
    benchmark::DoNotOptimize(n);
    benchmark::DoNotOptimize(buf.data());
  }
}
BENCHMARK(BM_Link_EncodeJoint);

// Host side of one closed-loop request: $J then $Q.
void BM_Link_EncodeJointQuery(benchmark::State& st) {
  std::array<std::uint8_t, 2 * line::kMaxFrameBytes> buf{};
  std::uint32_t seq = 0;
  for (auto _ : st) {
    seq = line::next_seq(seq);
    const std::size_t n = line::format_joint(buf, seq, sample_mdeg(seq));
    seq = line::next_seq(seq);
    const std::size_t m = line::format_query(std::span<std::uint8_t>(buf.data() + n, buf.size() - n), seq);
    benchmark::DoNotOptimize(m);
    benchmark::DoNotOptimize(buf.data());
  }
}
BENCHMARK(BM_Link_EncodeJointQuery);

// Host side of one closed-loop reply: the 71 bytes of a $S through the line assembler and the parser.
void BM_Link_DecodeState(benchmark::State& st) {
  constexpr std::size_t kVariants = 64;
  std::vector<line::FrameBuffer> frames(kVariants);
  for (std::size_t k = 0; k < kVariants; ++k)
    if (line::format_state(frames[k], static_cast<std::uint32_t>(k), sample_mdeg(static_cast<std::uint32_t>(k)),
                           line::flag::kServoOn | line::flag::kMoving) != line::kStateFrameBytes)
      st.SkipWithError("format_state failed");
  line::LineAssembler assembler;
  std::size_t k = 0;
  std::int64_t checksum = 0;
  for (auto _ : st) {
    const line::FrameBuffer& f = frames[k++ % kVariants];
    for (std::size_t i = 0; i < line::kStateFrameBytes; ++i) {
      if (assembler.push(f[i])) {
        const line::ParseResult p = line::parse_frame(assembler.line());
        checksum += p.frame.joints_mdeg[0];
      }
    }
    benchmark::DoNotOptimize(checksum);
  }
  if (checksum == 0) st.SkipWithError("no frame decoded");
}
BENCHMARK(BM_Link_DecodeState);

// A whole closed-loop cycle of DensoLink (set_target, poll → $J+$Q written; poll → $S read, parsed,
// feedback updated) against a scripted robot on a MemoryBytePipe that answers each $Q at once. The
// robot's share (reading the request, parsing the $Q, formatting the $S) is inside the time; it is
// about one DecodeState + one format_state.
void BM_Link_HostClosedLoopCycle(benchmark::State& st) {
  vf2::hal::MemoryBytePipe pipe;
  (void)pipe.device().open();
  const LinkCase c{RobotLinkMode::ClosedLoop, 115'200};
  vf2::drivers::denso::DensoLink link(pipe.host(), link_config(c, "memory"));
  if (link.activate(0) != vf2::hal::LinkResult::Ok) {
    st.SkipWithError("activate failed");
    return;
  }
  std::array<std::uint8_t, 512> in{};
  line::FrameBuffer reply{};
  Nanoseconds now = 0;
  std::uint64_t expected = 0;
  for (auto _ : st) {
    now += 16'000'000;
    (void)link.set_target(target_at(now));
    link.poll(now);  // writes $J + $Q (the first cycle also $V)
    const auto got = pipe.device().read(in, 0);
    if (got.bytes < line::kQueryFrameBytes) {
      st.SkipWithError("the link sent no request");
      break;
    }
    const auto q = line::parse_frame(std::span<const std::uint8_t>(in.data() + got.bytes - line::kQueryFrameBytes,
                                                                   line::kQueryFrameBytes));
    const std::size_t n = line::format_state(reply, q.frame.seq, sample_mdeg(q.frame.seq), line::flag::kServoOn);
    (void)pipe.device().write(std::span<const std::uint8_t>(reply.data(), n), 0);
    link.poll(now + 1'000'000);  // reads and parses the $S
    if (link.feedback().count != ++expected) {
      st.SkipWithError("the scripted reply was not accepted");
      break;
    }
  }
}
BENCHMARK(BM_Link_HostClosedLoopCycle);

constexpr const char* kLinkFilter = "^BM_Link_";

// ---- the benchmark ------------------------------------------------------------------------------------
struct LinkOptions {
  bool quick = false;
  bool realtime = true;
  bool cpu = true;
  bool console = false;  // Google Benchmark's own table on stdout
  RealtimeOptions rt;
};

struct LinkMeasurement {
  std::vector<CycleRun> lockstep, realtime;
  std::vector<vf2bench::GbenchResult> cpu;
};

std::size_t lockstep_cycles(const LinkOptions& o) { return o.quick ? 100 : 1000; }
std::size_t realtime_cycles(const LinkCase& c, const LinkOptions& o) {
  // About 0.5 s (quick) / 5 s per case.
  const double cycle_s = c.mode == RobotLinkMode::OpenLoop ? (c.baud >= 115'200 ? 0.020 : 0.025)
                                                           : static_cast<double>(line::closed_loop_exchange_time(
                                                                 c.baud, kResponseTime)) * 1e-9;
  return static_cast<std::size_t>(std::max(10.0, (o.quick ? 0.5 : 5.0) / cycle_s));
}

LinkMeasurement measure(const LinkOptions& o) {
  LinkMeasurement m;
  for (const LinkCase& c : kCases) m.lockstep.push_back(run_lockstep(c, lockstep_cycles(o)));
  if (o.realtime)
    for (const LinkCase& c : kCases) m.realtime.push_back(run_realtime(c, realtime_cycles(c, o), o.rt));
  if (o.cpu) {
    vf2bench::GbenchOptions g;
    g.min_time_s = o.quick ? 0.02 : 0.2;
    g.repetitions = o.quick ? 3 : 5;
    g.console = o.console;
    m.cpu = vf2bench::run_gbench(kLinkFilter, g);
  }
  return m;
}

vf2bench::Section section(const LinkMeasurement& m, const LinkOptions& o) {
  vf2bench::Section s;
  s.results["response_time_ms"] = ms(kResponseTime);
  s.results["lockstep_step_us"] = static_cast<double>(kLockstepStep) / 1000.0;
  vf2bench::Json lock = vf2bench::Json::array();
  for (const CycleRun& r : m.lockstep) lock.push_back(run_json(r));
  s.results["lockstep"] = std::move(lock);
  vf2bench::Json rt = vf2bench::Json::array();
  for (const CycleRun& r : m.realtime) rt.push_back(run_json(r));
  s.results["realtime"] = std::move(rt);
  s.results["cpu"] = vf2bench::to_json(m.cpu);
  for (const CycleRun& r : m.lockstep) s.summary.push_back(run_line("lockstep", r));
  for (const CycleRun& r : m.realtime) s.summary.push_back(run_line("realtime", r));
  for (const auto& g : m.cpu)
    s.summary.push_back(vf2bench::format("cpu      %-28s %8.1f ns per cycle (median of %zu)%s", g.name.c_str(),
                                         g.cpu_ns_median, g.cpu_ns.size(),
                                         g.error.empty() ? "" : (" ERROR " + g.error).c_str()));
  auto add_targets = [&](const char* kind, const std::vector<CycleRun>& runs) {
    for (const CycleRun& r : runs) {
      if (r.cycles_ms.empty() || r.limit_ms <= 0) continue;
      s.targets.push_back({std::string(kind) + " " + case_label(r.link_case) + " mean cycle / (wire + response)",
                           vf2bench::distribution(r.cycles_ms).mean / r.limit_ms, kWithin, "x", true});
    }
  };
  add_targets("lockstep", m.lockstep);
  add_targets("realtime", m.realtime);
  if (o.quick)
    s.quick_reduces = "100 lockstep cycles per case instead of 1,000; about 0.5 s of real-time cycles per case "
                      "instead of 5 s; Google Benchmark 3 repetitions of 0.02 s instead of 5 of 0.2 s";
  return s;
}

int run_link(int argc, char** argv) {
  CLI::App app{"DensoLink <-> MockDenso (2.7 ms response) in open and closed loop at 115,200 and 38,400 baud: cycle "
               "mean/p50/p99 against wire time + response time, in lockstep (simulated clock, 20 us steps) and in "
               "real time over a pty, and the host's CPU cost per cycle (Google Benchmark).",
               "vf2bench link"};
  LinkOptions o;
  bool json = false;
  long poll_us = o.rt.poll_period / 1000;
  app.add_flag("--quick", o.quick, "100 lockstep cycles, ~0.5 s real time per case, short Google Benchmark runs");
  app.add_flag("--json", json, "print one JSON document (machine, results, targets) instead of the summary");
  app.add_flag_callback("--no-realtime", [&o] { o.realtime = false; }, "leave out the real-time runs over a pty");
  app.add_flag_callback("--no-cpu", [&o] { o.cpu = false; }, "leave out the Google Benchmark CPU cost");
  app.add_option("--poll-us", poll_us, "real time: the link is polled every N us (the control task's 1 kHz)")
      ->check(vf2::tools::whole_number(20L, 100'000L))
      ->type_name("N")
      ->capture_default_str();
  app.add_option("--priority", o.rt.host_priority,
                 "real time: the host thread's SCHED_FIFO priority, the mock's 10 below (0 = SCHED_OTHER)")
      ->check(vf2::tools::whole_number(0, 99))
      ->type_name("P")
      ->capture_default_str();
  if (auto code = vf2::tools::parse_command_line(app, argc, argv)) return *code;
  o.rt.poll_period = static_cast<Nanoseconds>(poll_us) * 1000;
  if (app.count("--priority") > 0) o.rt.mock_priority = o.rt.host_priority > 10 ? o.rt.host_priority - 10 : 0;
  o.console = false;
  const LinkMeasurement m = measure(o);
  const vf2bench::Section s = section(m, o);
  if (json) {
    const vf2bench::Json doc{{"machine", vf2bench::machine_description()},
                             {"results", s.results},
                             {"targets", vf2bench::to_json(s.targets)}};
    std::printf("%s\n", vf2::tools::json_text(doc).c_str());
  } else {
    std::printf("machine: %s\n", vf2bench::machine_description().c_str());
    for (const auto& l : s.summary) std::printf("%s\n", l.c_str());
    for (const auto& target : s.targets) std::printf("%s\n", target.describe().c_str());
  }
  bool failed = false;
  for (const auto& r : m.lockstep) failed = failed || !r.error.empty();
  for (const auto& r : m.realtime) failed = failed || !r.error.empty();
  return failed ? 1 : 0;
}

vf2bench::Section collect(const vf2bench::SuiteOptions& suite) {
  LinkOptions o;
  o.quick = suite.quick;
  const LinkMeasurement m = measure(o);
  for (const auto& r : m.lockstep)
    if (!r.error.empty()) throw std::runtime_error("link lockstep " + case_label(r.link_case) + ": " + r.error);
  return section(m, o);
}

const vf2bench::Registrar kLinkRegistrar{
    "link", "robot-link cycle vs wire + response time (open/closed loop, 115,200/38,400 baud) and its CPU cost",
    run_link, collect, 40};

}  // namespace
