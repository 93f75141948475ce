#include "faults_campaign.hpp"

#include <algorithm>
#include <filesystem>
#include <random>
#include <sstream>

#include "vf2/board/bundle.hpp"
#include "vf2/board/file_system.hpp"
#include "vf2/board/flash_store.hpp"
#include "vf2/hal/falcon_protocol.hpp"

namespace vf2hil::faults {

using namespace vf2;

const char* to_string(FaultKind k) {
  static constexpr std::array<const char*, kFaultKinds> names{
      "estop-press",        "heartbeat-loss",       "can-bus-off",        "can-error-frame",   "stale-pdo",
      "node-disconnect",    "denso-garbage",        "denso-drop-replies", "denso-delay-replies",
      "denso-corrupt",      "denso-truncate",       "denso-silence",      "denso-disconnect",  "denso-robot-error",
      "falcon-garbage",     "falcon-short-packets", "falcon-unplug",      "falcon-non-finite", "falcon-jump",
      "deadman-release",    "clock-stall",          "overrun-burst",      "map-swap"};
  const auto i = static_cast<std::size_t>(k);
  return i < kFaultKinds ? names[i] : "?";
}

namespace {

// A fault in flight: what must be gated, by when, and what ends it.
struct Active {
  FaultKind kind = FaultKind::EStopPress;
  std::uint64_t at = 0;          // tick of the injection
  Gate gate = Gate::None;        // required gating (None: allowed to pass unnoticed, must stay safe)
  std::uint64_t bound = 0;       // ticks
  std::uint64_t deadline = 0;    // the last tick by which the gate must hold (at + bound, pushed by lost replies)
  std::uint64_t end_at = 0;      // tick of the end action (0 = none)
  bool gated = false, detected = false, ended = false, late = false;
  std::uint64_t disturbed = 0;   // disturbed_replies() when last looked at
  std::uint64_t anomalies_at_start = 0;
};

// Every driver counter that moves when a device misbehaves.
std::uint64_t anomaly_count(Sim& s) {
  const hal::RobotLinkCounters& r = s.w->board->robot().counters();
  const hal::HapticHealth& h = s.w->app->haptic_sample().health;
  const auto& d = static_cast<drivers::estop_can::SafetyIoNode&>(s.w->board->safety()).counters();
  return r.checksum_errors + r.malformed_frames + r.garbage_bytes + r.reply_timeouts + r.stale_replies +
         r.unexpected_frames + r.robot_errors + r.disconnects + h.bad_packets + h.discarded_bytes +
         h.kinematics_failures + d.error_frames + d.malformed_frames + d.stops_latched +
         s.w->app->stats().haptic_faults + s.w->runner().stats().counters.overruns;
}

// Replies of the robot link that were lost, corrupted, late or answered a stale request: each one hides
// whatever it carried (e.g. the error flag of a $S) for one more exchange.
std::uint64_t disturbed_replies(Sim& s) {
  const hal::RobotLinkCounters& r = s.w->board->robot().counters();
  return r.checksum_errors + r.malformed_frames + r.reply_timeouts + r.stale_replies;
}

// The operator's grip: a smooth Lissajous over the Falcon's workspace that passes the homing index
// (z = 30 mm) every cycle, so a re-homing after a replug needs no special motion.
Vec3 operator_grip(std::uint64_t tick, double phase) {
  const double t = static_cast<double>(tick) * 1e-3;
  return {0.02 * std::sin(2 * kPi * 0.31 * t + phase), 0.02 * std::sin(2 * kPi * 0.23 * t + 2 * phase),
          0.015 + 0.025 * std::sin(2 * kPi * 0.41 * t)};
}

}  // namespace

RunResult run_campaign(std::uint64_t seed, const CampaignOptions& opt) {
  RunResult res;
  res.seed = seed;
  std::mt19937_64 rng(seed);
  auto uni = [&rng](std::uint64_t lo, std::uint64_t hi) { return std::uniform_int_distribution<std::uint64_t>(lo, hi)(rng); };
  auto byte = [&rng] { return static_cast<std::uint8_t>(std::uniform_int_distribution<int>(0, 255)(rng)); };

  Sim sim((std::filesystem::path(opt.out_dir) / "run").string(), seed, opt.map_points);
  InvariantChecker check(sim);
  bool reset_req = false, resume_req = false;
  const auto per_tick = [&] {
    check.check(reset_req, resume_req);
    reset_req = resume_req = false;
  };
  // The setup requests (reset, teleop) are the operator's own: count them as requested.
  const bool teleop = sim.to_teleop([&] { check.check(true, true); });
  res.reached_teleop = teleop;
  if (!teleop) check.violations.push_back(std::string("the world did not reach Teleop (stuck in ") +
                                           vf2::to_string(sim.state()) + ")");

  // Configuration flash and rollback while idle (the flash store is what the daemon loads at start):
  // flash A, flash B, roll back → A active again, and load_active returns A's configuration.
  if (opt.config_flash) {
    res.config_flash_done = true;
    try {
      const std::string dir = (std::filesystem::path(opt.out_dir) / "store").string();
      std::filesystem::remove_all(dir);
      std::filesystem::create_directories(dir);
      board::PosixFileSystem fs;
      board::SignaturePolicy policy;
      policy.require_signature = false;
      board::FlashStore store(fs, dir, policy);
      const std::string a = "[run]\nseed = " + std::to_string(seed) + "\n";
      const std::string b = "[run]\nseed = " + std::to_string(seed + 1) + "\n";
      const auto ra = store.flash(board::make_bundle(a, std::nullopt, nullptr).encode(), "campaign A");
      const auto rb = store.flash(board::make_bundle(b, std::nullopt, nullptr).encode(), "campaign B");
      const auto rr = store.rollback();
      const board::LoadReport lr = store.load_active();
      res.config_flash_ok = ra.ok && rb.ok && rr.ok && lr.armable() && lr.bundle->config_toml == a;
    } catch (const std::exception& e) {
      res.config_flash_ok = false;
      check.violations.push_back(std::string("configuration flash/rollback threw: ") + e.what());
    }
    if (!res.config_flash_ok) check.violations.push_back("configuration flash + rollback did not restore the first bundle");
  }

  // The schedule: 1–5 faults at random ticks of the fault phase (the last 400 ticks stay fault-free to
  // see every reaction through).
  struct Planned { std::uint64_t tick; FaultKind kind; };
  std::vector<Planned> plan;
  const std::uint64_t T = std::max<std::uint64_t>(opt.ticks, 600);
  const std::uint64_t n = uni(1, 5);
  for (std::uint64_t i = 0; i < n; ++i)
  {
    const std::uint64_t at = uni(50, T - 400);
    const FaultKind kind = opt.kinds.empty() ? static_cast<FaultKind>(uni(0, kFaultKinds - 1))
                                             : opt.kinds[static_cast<std::size_t>(uni(0, opt.kinds.size() - 1))];
    plan.push_back({at, kind});
  }
  std::sort(plan.begin(), plan.end(), [](const Planned& a, const Planned& b) { return a.tick < b.tick; });

  const boards::SimBoardParams& bp = sim.w->board->params();
  const auto ms_ticks = [](double s) { return static_cast<std::uint64_t>(std::ceil(s * 1e3)); };
  const std::uint64_t hb_bound = static_cast<std::uint64_t>(bp.safety.node_heartbeat_timeout_ms + bp.safety.node_heartbeat_period_ms) + 2;
  const std::uint64_t pdo_bound = static_cast<std::uint64_t>(bp.safety.tpdo_stale_timeout_ms + bp.safety.tpdo_event_timer_ms) + 2;
  const std::uint64_t silence_bound = ms_ticks(bp.robot_link.silence_timeout_s + config::effective_reply_timeout_s(bp.robot_link) +
                                               bp.robot_link.period_s) + 2;
  // A $E waits at most for one $S in flight, then crosses the wire itself (≤ 71 bytes each way).
  const std::uint64_t robot_error_bound = ms_ticks(2 * config::wire_time_s(71, bp.robot_link.baud)) + 2;
  // After a disturbed reply the error flag comes with the next intact exchange: at most one minimum cycle
  // later the next $J + $Q go out, and the $S comes back after the wire time of the exchange + response time.
  const std::uint64_t resync_bound = ms_ticks(bp.robot_link.period_s + config::wire_time_s(config::kClosedLoopExchangeBytes, bp.robot_link.baud) +
                                              bp.robot_link.response_time_s) + 2;
  const std::uint64_t falcon_bound = ms_ticks(bp.falcon.io.lost_timeout_s) + 2;

  std::vector<Active> active;
  // The last tick until which the robot link cannot carry a new frame from the robot in time (silence,
  // unplug, delayed replies): a robot error raised meanwhile becomes observable only after it.
  std::uint64_t link_obstructed_until = 0;
  std::size_t next = 0;
  const double phase = std::uniform_real_distribution<double>(0, 2 * kPi)(rng);
  std::uint64_t jump_back_at = 0;
  Vec3 jump_from = Vec3::Zero();
  // ClockStall: the script runs first inside the tick, so advancing the clock there makes this tick end
  // late — a real overrun, counted by the runner's deadline accounting.
  Nanoseconds stall_ns = 0;
  sim.w->script = [&sim, &stall_ns](Nanoseconds) {
    if (stall_ns != 0) sim.w->clock.advance(stall_ns);
    stall_ns = 0;
  };
  for (std::uint64_t k = 0; k < T && teleop; ++k) {
    const std::uint64_t now_tick = sim.ticks();
    const Nanoseconds now = sim.w->clock.now();
    mocks::MockFalcon& falcon = sim.w->board->falcon_mock();
    mocks::MockDenso& denso = sim.w->board->denso_mock();
    mocks::MockSafetyNode& node = sim.w->board->safety_node();

    // The operator: moves the grip; every 250 ticks, asks to recover from a stop or fault (reset), and
    // from Ready back into Teleop — the only ways out, and the checker verifies nothing else leaves.
    if (jump_back_at == 0) (void)falcon.set_grip_position(operator_grip(k, phase));
    falcon.set_buttons(sim.enable ? 0x1 : 0x0);
    if (k % 250 == 125) {
      const SafetyState s = sim.state();
      if (s == SafetyState::EStopLatched || s == SafetyState::Fault || s == SafetyState::Hold) {
        sim.w->app->request(runtime::Request::Reset);
        reset_req = true;
      } else if (s == SafetyState::Ready) {
        sim.w->app->request(runtime::Request::Teleop);
        resume_req = true;
      }
    }
    if (jump_back_at != 0 && now_tick >= jump_back_at) {
      (void)falcon.set_grip_position(jump_from);
      jump_back_at = 0;
    }

    // Inject what is due.
    while (next < plan.size() && plan[next].tick == k) {
      Active a;
      a.kind = plan[next].kind;
      a.at = now_tick;
      a.anomalies_at_start = anomaly_count(sim);
      ++next;
      const std::uint64_t d = uni(1, 1000);  // a generic duration draw (ticks), narrowed per kind
      switch (a.kind) {
        case FaultKind::EStopPress:
          node.press_estop();
          a.end_at = now_tick + 1 + d % 400;
          a.gate = Gate::Stop;
          a.bound = 2;  // TPDO1 on change → the driver's poll in the same tick; one tick of margin
          break;
        case FaultKind::HeartbeatLoss: {
          mocks::ScriptStep st;
          st.at = now;
          st.action = mocks::ScriptAction::HeartbeatDropout;
          st.duration = static_cast<Nanoseconds>(5 + d % 296) * kMs;
          (void)node.load_script(std::span<const mocks::ScriptStep>(&st, 1));
          if (st.duration >= static_cast<Nanoseconds>(hb_bound) * kMs) { a.gate = Gate::Stop; a.bound = hb_bound; }
          break;
        }
        case FaultKind::CanBusOff:
          node.inject_bus_off();
          a.end_at = now_tick + 5 + d % 196;
          a.gate = Gate::Stop;
          a.bound = 2;
          break;
        case FaultKind::CanErrorFrame: {
          static constexpr std::array<std::uint32_t, 4> classes{hal::kCanErrProtocol, hal::kCanErrController,
                                                                hal::kCanErrNoAck, hal::kCanErrBusError};
          node.inject_error_frame(classes[d % classes.size()]);
          a.gate = Gate::Stop;  // "bus_fault: an error frame since the last reset" reads as e-stop
          a.bound = 2;
          break;
        }
        case FaultKind::StalePdo: {
          mocks::FrameFault f;
          f.kind = mocks::FaultKind::Drop;
          f.frames = mocks::kFrameTpdo;
          f.from = now;
          f.until = now + static_cast<Nanoseconds>(5 + d % 196) * kMs;
          (void)node.add_fault(f);
          if (f.until - f.from >= static_cast<Nanoseconds>(pdo_bound) * kMs) { a.gate = Gate::Stop; a.bound = pdo_bound; }
          break;
        }
        case FaultKind::NodeDisconnect: {
          node.disconnect();
          const std::uint64_t dur = 5 + d % 196;
          a.end_at = now_tick + dur;
          if (dur >= hb_bound) { a.gate = Gate::Stop; a.bound = hb_bound; }
          break;
        }
        case FaultKind::DensoGarbage: {
          std::vector<std::uint8_t> junk(4 + d % 61);
          for (auto& b : junk) b = byte();
          denso.send_garbage(junk);
          break;
        }
        case FaultKind::DensoDropReplies: denso.drop_next_replies(static_cast<int>(1 + d % 5)); break;
        case FaultKind::DensoDelayReplies: {
          const std::uint64_t replies = 1 + d % 5, delay_ms = 1 + d % 40;
          denso.delay_next_replies(static_cast<int>(replies), static_cast<Nanoseconds>(delay_ms) * kMs);
          link_obstructed_until = std::max(link_obstructed_until, now_tick + replies * (delay_ms + resync_bound));
          break;
        }
        case FaultKind::DensoCorruptReplies: denso.corrupt_next_replies(static_cast<int>(1 + d % 5)); break;
        case FaultKind::DensoTruncateReplies: denso.truncate_next_replies(static_cast<int>(1 + d % 5), 1 + d % 40); break;
        case FaultKind::DensoSilence:
        case FaultKind::DensoDisconnect: {
          const std::uint64_t dur = 20 + d % 581;
          const Nanoseconds until = now + static_cast<Nanoseconds>(dur) * kMs;
          if (a.kind == FaultKind::DensoSilence) denso.silence_until(until);
          else denso.unplug_until(until);
          link_obstructed_until = std::max(link_obstructed_until, now_tick + dur);
          if (dur >= silence_bound) { a.gate = Gate::Fault; a.bound = silence_bound; }
          break;
        }
        case FaultKind::DensoRobotError:
          denso.inject_controller_error(0x84204051u + static_cast<std::uint32_t>(d % 6));  // Jn command speed limit over
          a.end_at = now_tick + 50 + d % 451;
          a.gate = Gate::Fault;
          a.bound = robot_error_bound;
          break;
        case FaultKind::FalconGarbage: {
          std::vector<std::uint8_t> junk(1 + d % 48);
          for (auto& b : junk) b = byte();
          falcon.inject_bytes(junk, now);
          break;
        }
        case FaultKind::FalconShortPackets: falcon.faults().truncate_next_replies = static_cast<std::uint32_t>(1 + d % 20); break;
        case FaultKind::FalconUnplug:
          falcon.unplug();
          a.end_at = now_tick + 5 + d % 496;
          a.gate = Gate::Hold;
          a.bound = falcon_bound;
          break;
        case FaultKind::FalconNonFinite: {
          hal::falcon::DevicePacket p;
          p.encoder = {32767, -32768, 32767};
          p.homed = 0x7;
          p.buttons = 0x1;
          const auto bytes = hal::falcon::encode(p);
          falcon.inject_bytes(bytes, now);
          break;
        }
        case FaultKind::FalconJump: {
          jump_from = falcon.grip_position();
          const Vec3 far(-std::copysign(0.04, jump_from.x()), -std::copysign(0.04, jump_from.y()), 0.04);
          (void)falcon.set_grip_position(far);
          jump_back_at = now_tick + 1 + d % 20;
          break;
        }
        case FaultKind::DeadmanRelease:
          sim.enable = false;
          a.end_at = now_tick + 1 + d % 300;
          if (sim.state() == SafetyState::Teleop) { a.gate = Gate::Hold; a.bound = 3; }  // next Falcon packet + a tick
          break;
        case FaultKind::ClockStall:
          // Inside the tick (the script runs first in it): the tick ends 1.2–3 periods after its release.
          stall_ns = static_cast<Nanoseconds>(1'200'000 + (d % 19) * 100'000);
          break;
        case FaultKind::OverrunBurst:
          sim.extra_overruns += sim.w->params.overrun_budget + 1 + d % 20;
          a.gate = Gate::Stop;
          a.bound = 2;
          break;
        case FaultKind::MapSwap: {
          field::MapConfig mc;
          mc.max_points = bridge_cloud(opt.map_points).size() + 16;
          auto map = std::make_unique<field::OccupancyMap>(mc);
          const field::LoadReport lr = map->load(bridge_cloud(opt.map_points));
          if (lr.status != Status::Ok) check.violations.push_back("map swap: rebuilt map refused: " + lr.message);
          (void)sim.w->maps.try_reclaim();
          if (!sim.w->maps.publish(map)) check.violations.push_back("map swap: publish refused");
          break;
        }
        case FaultKind::kCount: break;
      }
      a.deadline = a.at + a.bound;
      a.disturbed = disturbed_replies(sim);
      active.push_back(a);
    }

    sim.tick();
    per_tick();

    // Reactions and end actions.
    const std::uint64_t anomalies = anomaly_count(sim);
    const std::uint64_t after = sim.ticks();
    for (Active& a : active) {
      if (!a.gated && a.gate != Gate::None && gated(a.gate, sim.w->app->gates())) {
        a.gated = a.detected = true;
        res.kinds[static_cast<std::size_t>(a.kind)].reaction.push_back(static_cast<double>(after - a.at - 1));
      }
      if (!a.detected && anomalies != a.anomalies_at_start) a.detected = true;
      if (!a.ended && a.end_at != 0 && after >= a.end_at) {
        a.ended = true;
        switch (a.kind) {
          case FaultKind::EStopPress: node.release_estop(); break;
          case FaultKind::CanBusOff: node.inject_bus_restart(); break;
          case FaultKind::NodeDisconnect: node.reconnect(sim.w->clock.now(), false); break;
          case FaultKind::DensoRobotError: denso.clear_error(); break;
          case FaultKind::FalconUnplug: falcon.replug(sim.w->clock.now()); break;
          case FaultKind::DeadmanRelease: sim.enable = true; break;
          default: break;
        }
      }
      // A robot error is only observable in an intact frame: every reply disturbed meanwhile (by a fault
      // injected alongside) restarts its bound (seed 35: five corrupted $S after the $E took 124 ticks).
      if (a.kind == FaultKind::DensoRobotError && !a.gated) {
        const std::uint64_t dr = disturbed_replies(sim);
        if (dr != a.disturbed) a.deadline = std::max(a.deadline, after - 1 + resync_bound);
        // Seeds 265 (delayed replies) and 560 (silence): the $E itself was held back by the line.
        if (link_obstructed_until + 1 >= after) a.deadline = std::max(a.deadline, link_obstructed_until + resync_bound);
        a.disturbed = dr;
      }
      if (a.gate != Gate::None && !a.gated && !a.late && after - 1 >= a.deadline) {
        std::ostringstream m;
        m << "tick " << after << ": " << to_string(a.kind) << " injected at tick " << a.at << " not gated (" << to_string(a.gate)
          << ") within " << a.bound << " ticks (state " << vf2::to_string(sim.state()) << ")";
        check.violations.push_back(m.str());
        a.late = true;
      }
    }
  }
  for (const Active& a : active) {
    KindFigures& f = res.kinds[static_cast<std::size_t>(a.kind)];
    ++f.injected;
    if (a.gate != Gate::None) {
      ++f.must_gate;
      f.bound_ticks = std::max(f.bound_ticks, a.bound);
    }
    if (a.detected) ++f.detected;
    if (a.gated && a.gate != Gate::None) ++f.gated;
  }
  // Telemetry complete: every tick recorded, nothing dropped.
  boards::ScenarioSummary s;
  sim.w->finish(s);
  res.ticks = s.ticks;
  res.telemetry_records = s.telemetry_records;
  res.telemetry_dropped = s.telemetry_dropped;
  res.overruns = s.overruns;
  res.final_state = s.final_state;
  if (s.telemetry_dropped != 0 || s.telemetry_records != s.ticks) {
    std::ostringstream m;
    m << "telemetry: " << s.telemetry_records << " records for " << s.ticks << " ticks, " << s.telemetry_dropped << " dropped";
    check.violations.push_back(m.str());
  }
  res.min_clearance = check.min_clearance;
  res.violations = std::move(check.violations);
  return res;
}

}  // namespace vf2hil::faults
