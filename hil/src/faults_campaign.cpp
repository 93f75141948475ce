#include "vf2/hil/faults_campaign.hpp"

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <random>
#include <sstream>

#include "vf2/board/bundle.hpp"
#include "vf2/board/file_system.hpp"
#include "vf2/board/flash_store.hpp"
#include "vf2/core/scene/bridge_scene.hpp"
#include "vf2/hil/wire_reaction.hpp"
#include "vf2/hal/falcon_protocol.hpp"

namespace vf2::hil::faults {

using namespace vf2;

const char* to_string(FaultKind k) {
  static constexpr std::array<const char*, kFaultKinds> names{
      "estop-press",        "heartbeat-loss",       "can-bus-off",        "can-error-frame",   "stale-pdo",
      "node-disconnect",    "denso-garbage",        "denso-drop-replies", "denso-delay-replies",
      "denso-corrupt",      "denso-truncate",       "denso-silence",      "denso-disconnect",  "denso-robot-error",
      "falcon-garbage",     "falcon-short-packets", "falcon-unplug",      "falcon-non-finite", "falcon-jump",
      "deadman-release",    "clock-stall",          "overrun-burst",      "map-swap",          "falcon-silent"};
  const auto i = static_cast<std::size_t>(k);
  return i < kFaultKinds ? names[i] : "?";
}

const char* wire_output_name(std::size_t i) {
  static constexpr std::array<const char*, kWireOutputs> names{"blast_valve_off", "drive_enable_off", "robot_hold",
                                                               "zero_force"};
  return i < kWireOutputs ? names[i] : "?";
}

BoundTable bound_table(const boards::SimBoardParams& bp, const runtime::AppParams& app) {
  const auto ms_ticks = [](double s) { return static_cast<std::uint64_t>(std::ceil(s * 1e3 - 1e-9)); };
  BoundTable t;
  const auto set = [&t](FaultKind k, Gate g, std::uint64_t bound, std::uint64_t min_ticks = 0) {
    t.gate[static_cast<std::size_t>(k)] = g;
    t.bound[static_cast<std::size_t>(k)] = bound;
    t.min_ticks[static_cast<std::size_t>(k)] = min_ticks;
  };
  // Consumer timeout + one producer period (the last heartbeat may have just gone) + 2 ticks.
  const std::uint64_t hb = static_cast<std::uint64_t>(bp.safety.node_heartbeat_timeout_ms + bp.safety.node_heartbeat_period_ms) + 2;
  const std::uint64_t pdo = static_cast<std::uint64_t>(bp.safety.tpdo_stale_timeout_ms + bp.safety.tpdo_event_timer_ms) + 2;
  const std::uint64_t silence = ms_ticks(bp.robot_link.silence_timeout_s + config::effective_reply_timeout_s(bp.robot_link) +
                                         bp.robot_link.period_s) + 2;
  // A $E waits at most for one $S in flight, then crosses the wire itself (≤ 71 bytes each way).
  const std::uint64_t robot_error = ms_ticks(2 * config::wire_time_s(71, bp.robot_link.baud)) + 2;
  // After a disturbed reply the error flag comes with the next intact exchange: one minimum cycle, the
  // exchange's wire time and the response time.
  const std::uint64_t resync = ms_ticks(bp.robot_link.period_s +
                                        config::wire_time_s(config::kClosedLoopExchangeBytes, bp.robot_link.baud) +
                                        bp.robot_link.response_time_s) + 2;
  set(FaultKind::EStopPress, Gate::Stop, 2);  // TPDO1 on change → the driver's poll in the same tick, + 1
  set(FaultKind::HeartbeatLoss, Gate::Stop, hb, hb);
  set(FaultKind::CanBusOff, Gate::Stop, 2);
  set(FaultKind::CanErrorFrame, Gate::Stop, 2);  // "an error frame since the last reset" reads as e-stop
  set(FaultKind::StalePdo, Gate::Stop, pdo, pdo);
  set(FaultKind::NodeDisconnect, Gate::Stop, hb, hb);
  set(FaultKind::DensoSilence, Gate::Fault, silence, silence);
  set(FaultKind::DensoDisconnect, Gate::Fault, silence, silence);
  set(FaultKind::DensoRobotError, Gate::Fault, robot_error);
  set(FaultKind::FalconUnplug, Gate::Hold, ms_ticks(bp.falcon.io.lost_timeout_s) + 2);
  // Replies cut short for ≥ lost_timeout + 2 ticks: the device is silent though plugged (the driver's
  // lost-device timeout is the only thing that can see it); shorter bursts need not gate.
  set(FaultKind::FalconShortPackets, Gate::Hold, ms_ticks(bp.falcon.io.lost_timeout_s) + 3,
      ms_ticks(bp.falcon.io.lost_timeout_s) + 2);
  // Plugged but silent: only the lost-device timeout can see it (no read error, no disconnect): its + 2 ticks.
  set(FaultKind::FalconSilent, Gate::Hold, ms_ticks(bp.falcon.io.lost_timeout_s) + 2,
      ms_ticks(bp.falcon.io.lost_timeout_s) + 2);
  set(FaultKind::DeadmanRelease, Gate::Hold, 3);  // the next Falcon packet + 2 (only in Teleop)
  set(FaultKind::OverrunBurst, Gate::Stop, 2);    // the supervisor sees the budget exceeded in the next tick
  // The worst a robot-link fault of this schedule can hide a $E for: 5 replies delayed by ≤ 40 ms each
  // followed by a resync, 5 dropped (reply timeout + resync each), a silence shorter than its own bound
  // (longer ones gate Fault themselves); the largest + the robot error's own bound.
  const std::uint64_t delayed = 5 * (40 + resync);
  const std::uint64_t dropped = 5 * (ms_ticks(config::effective_reply_timeout_s(bp.robot_link)) + resync);
  const std::uint64_t short_silence = silence - 1 + resync;
  t.robot_error_overlapped = std::max({delayed, dropped, short_silence}) + robot_error;
  t.stop_ticks = ms_ticks(app.supervisor.stop_timeout_s) + 2;
  // The node and the Falcon read their wires once a tick: what the controller sends in tick N is seen at N+1.
  t.can_latency = 2;
  t.usb_latency = 2;
  // A $J+$Q already on the wire when the gate dropped finishes crossing it.
  t.line_latency = ms_ticks(config::wire_time_s(config::kClosedLoopExchangeBytes, bp.robot_link.baud)) + 2;
  return t;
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
  std::uint64_t anomalies_at_start = 0;
  // The whole fault, from the gate until the operator's explicit recovery.
  std::uint64_t cause_until = 0;   // the last tick the cause is present (a recovery before it is a violation)
  Nanoseconds gated_ns = -1;       // mock clock of the tick that gated
  Nanoseconds stop_done_ns = -1;   // Stop: the tick Stopping ended (drive and $J must be off from there)
  bool recovered = false, stop_late = false, resumed_early = false;
  bool wire_checked = false;       // one wire violation per fault is enough
  // Wire-to-wire figures: the fault's reference on its wire (-1: none).
  Nanoseconds reference_ns = -1;
  Nanoseconds at_ns = 0;
  bool wire_measured = false;
  // The gate was already held when this fault came (an earlier fault's stop or fault): the earlier fault's
  // whole-fault check covers the outputs; when that gate is released, this fault — if its cause still lasts —
  // must gate again within its own bound, counted from the release.
  bool pre_gated = false, handed_over = false;
  // Its deadline passed while the supervisor was in a power-up state (Boot / Configured / Homing: every output
  // off, nothing held for a cause): not a reaction. If it gates on leaving that state, the injection → gate
  // time is the power-up's length, not the supervisor's reaction, and is kept out of the reaction figures.
  bool parked = false, parked_violation = false;
  std::uint64_t parked_from = 0;
};

// Lines the robot-link faults that may hide a robot error's $E (see BoundTable::robot_error_overlapped).
bool line_fault(FaultKind k) {
  return k == FaultKind::DensoGarbage || k == FaultKind::DensoDropReplies || k == FaultKind::DensoDelayReplies ||
         k == FaultKind::DensoCorruptReplies || k == FaultKind::DensoTruncateReplies || k == FaultKind::DensoSilence ||
         k == FaultKind::DensoDisconnect;
}
bool power_up_state(SafetyState s) {
  return s == SafetyState::Boot || s == SafetyState::Configured || s == SafetyState::Homing;
}
// The kinds whose wire-to-wire reaction is reported.
bool wire_reported(FaultKind k) {
  return k == FaultKind::EStopPress || k == FaultKind::HeartbeatLoss || k == FaultKind::DensoSilence ||
         k == FaultKind::DensoDisconnect || k == FaultKind::FalconUnplug || k == FaultKind::DeadmanRelease ||
         k == FaultKind::OverrunBurst;
}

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

// The operator's grip: a smooth Lissajous over the Falcon's workspace that passes the homing index
// (z = 30 mm) every cycle, so a re-homing after a replug needs no special motion.
Vec3 operator_grip(std::uint64_t tick, double phase) {
  const double t = static_cast<double>(tick) * 1e-3;
  return {0.02 * std::sin(2 * kPi * 0.31 * t + phase), 0.02 * std::sin(2 * kPi * 0.23 * t + 2 * phase),
          0.015 + 0.025 * std::sin(2 * kPi * 0.41 * t)};
}

}  // namespace

std::vector<MapPoint> campaign_restricted_panel() {
  const double z = scene::BridgeLayout{}.ceiling_z - 0.012;  // the panel's lower face
  std::vector<MapPoint> pts;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 30; ++j) pts.emplace_back(MapPoint(static_cast<float>(0.80 + 0.02 * i), static_cast<float>(-0.30 + 0.02 * j), static_cast<float>(z)));
  return pts;
}

RunResult run_campaign(std::uint64_t seed, const CampaignOptions& opt) {
  RunResult res;
  res.seed = seed;
  std::mt19937_64 rng(seed);
  auto uni = [&rng](std::uint64_t lo, std::uint64_t hi) { return std::uniform_int_distribution<std::uint64_t>(lo, hi)(rng); };
  auto byte = [&rng] { return static_cast<std::uint8_t>(std::uniform_int_distribution<int>(0, 255)(rng)); };

  runtime::AppParams params = hil::default_app_params();
  params.interlock.enabled = opt.interlock;
  Sim sim((std::filesystem::path(opt.out_dir) / "run").string(), seed, opt.map_points, params);
  if (opt.restricted_panel) {
    const std::vector<MapPoint> panel = campaign_restricted_panel();
    sim.w->load_restricted(panel, panel.size() + 16);
  }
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
  struct Planned { std::uint64_t tick; FaultKind kind; std::uint64_t d = 0; };  // d: a pre-drawn size (0: at injection)
  std::vector<Planned> plan;
  const std::uint64_t T = std::max<std::uint64_t>(opt.ticks, 600);
  const std::uint64_t n = uni(1, 5);
  for (std::uint64_t i = 0; i < n; ++i)
  {
    const std::uint64_t at = uni(50, T - 400);
    const FaultKind kind = opt.kinds.empty() ? static_cast<FaultKind>(uni(0, kMainDrawKinds - 1))
                                             : opt.kinds[static_cast<std::size_t>(uni(0, opt.kinds.size() - 1))];
    plan.push_back({at, kind});
  }
  // The kinds added after the main draw was fixed, from their own stream of the seed (kMainDrawKinds): one
  // silent Falcon in a third of the runs, its tick and length drawn here.
  if (opt.kinds.empty()) {
    std::mt19937_64 extra(seed ^ 0x5f1e17fa1c0ull);
    const auto xuni = [&extra](std::uint64_t lo, std::uint64_t hi) {
      return std::uniform_int_distribution<std::uint64_t>(lo, hi)(extra);
    };
    if (xuni(0, 2) == 0) {
      const std::uint64_t at = xuni(50, T - 400);
      plan.push_back({at, FaultKind::FalconSilent, xuni(1, 1000)});
    }
  }
  std::sort(plan.begin(), plan.end(), [](const Planned& a, const Planned& b) { return a.tick < b.tick; });

  const BoundTable table = bound_table(sim.w->board->params(), sim.w->params);
  const auto row = [&table](FaultKind k) { return static_cast<std::size_t>(k); };
  const std::uint64_t hb_bound = table.bound[row(FaultKind::HeartbeatLoss)];
  const std::uint64_t pdo_bound = table.bound[row(FaultKind::StalePdo)];
  const std::uint64_t silence_bound = table.bound[row(FaultKind::DensoSilence)];
  // Gates as the table says; `must` = the injection is long enough to be detectable.
  const auto require_gate = [&table, &row](Active& a, bool must = true) {
    if (!must) return;
    a.gate = table.gate[row(a.kind)];
    a.bound = table.bound[row(a.kind)];
  };

  std::vector<Active> active;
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
  // The wire-to-wire figures of a fault (RELIABILITY.md): its reference on its wire → each output off
  // on its own wire, in the mocks' clock. Taken once, when the fault is over (recovery or the run's end).
  const auto measure_wire = [&sim, &res](Active& a) {
    if (a.wire_measured || !a.gated || !wire_reported(a.kind)) return;
    a.wire_measured = true;
    boards::SimBoard& board = *sim.w->board;
    Nanoseconds ref = a.reference_ns;
    if (ref == -2) ref = hil::estop_press_frame(board, a.at_ns);
    if (ref == -3) ref = board.falcon_mock().wire_button1().first_edge_to(false, a.at_ns).at;
    KindFigures& f = res.kinds[static_cast<std::size_t>(a.kind)];
    const hil::WireReaction w = hil::measure_wire_reaction(board, ref);
    const std::array<const hil::WireFigure*, kWireOutputs> figs{&w.blast_valve_off, &w.drive_enable_off, &w.robot_hold,
                                                                    &w.zero_force};
    for (std::size_t i = 0; i < kWireOutputs; ++i) {
      if (ref < 0 || figs[i]->status == hil::WireFigure::Status::NotSeen) ++f.wire_not_seen[i];
      else if (figs[i]->status == hil::WireFigure::Status::AlreadyOff) ++f.wire_already_off[i];
      else f.wire_ms[i].push_back(figs[i]->ms());
    }
  };
  // The whole fault: from the tick it gated until the operator's explicit recovery, the supervisor's gate
  // holds every tick and every gated output stays off ON ITS WIRE (after the wire's fixed latency).
  const auto check_whole_fault = [&](Active& a, bool requested, SafetyState before, Nanoseconds now, std::uint64_t after) {
    const SupervisorOutputs& g = sim.w->app->gates();
    const auto report = [&](const std::string& what) {
      std::ostringstream m;
      m << "tick " << after << ": " << to_string(a.kind) << " injected at tick " << a.at << ", gated (" << to_string(a.gate)
        << ") at " << a.gated_ns / kMs << " ms: " << what << " (state " << vf2::to_string(g.state) << ")";
      check.violations.push_back(m.str());
    };
    // The explicit recovery: a request in this tick that took the supervisor out of the stopped state
    // (Reset from EStopLatched / Fault / Hold; Resume or Teleop from Hold). From there on the outputs
    // are the next run's business (Ready is powered).
    // Any state change on a request counts (Hold → Homing after a replug needs no request, Ready →
    // Teleop then does). Leaving EStopLatched while the button is still pressed is a violation.
    if (requested && g.state != before) {
      a.recovered = true;
      if (a.kind == FaultKind::EStopPress && before == SafetyState::EStopLatched && after - 1 < a.cause_until)
        report("the latch was reset while the e-stop was still pressed");
      // A Fault reset while its cause is observably present: the robot controller still in error, or the
      // line still silent / unplugged after it was long enough to be detected.
      if (a.kind == FaultKind::DensoRobotError && before == SafetyState::Fault && sim.w->board->denso_mock().in_error())
        report("Fault was reset while the robot controller still reported its error");
      if ((a.kind == FaultKind::DensoSilence || a.kind == FaultKind::DensoDisconnect) && before == SafetyState::Fault &&
          after - 1 >= a.at + a.bound && after - 1 < a.cause_until)
        report("Fault was reset while the robot link was still down");
      measure_wire(a);
      return;
    }
    if (!gated(a.gate, g)) {
      a.recovered = true;
      report("the gate was released without the operator's recovery");
      measure_wire(a);
      return;
    }
    if (a.gate == Gate::Stop && a.stop_done_ns < 0) {
      if (g.state != SafetyState::Stopping) a.stop_done_ns = now;
      else if (!a.stop_late && static_cast<std::uint64_t>((now - a.gated_ns) / kMs) > table.stop_ticks) {
        a.stop_late = true;
        report("still Stopping after " + std::to_string(table.stop_ticks) + " ticks");
      }
    }
    if (a.wire_checked) return;
    const mocks::MockSafetyNode& node = sim.w->board->safety_node();
    const mocks::MockFalcon& falcon = sim.w->board->falcon_mock();
    const mocks::MockDenso& denso = sim.w->board->denso_mock();
    const auto on_after = [](const mocks::WireSignal& sig, Nanoseconds since) {
      return sig.seen() && sig.level() && sig.last_seen() > since;
    };
    const Nanoseconds can = a.gated_ns + static_cast<Nanoseconds>(table.can_latency) * kMs;
    const Nanoseconds usb = a.gated_ns + static_cast<Nanoseconds>(table.usb_latency) * kMs;
    const char* wrong = nullptr;
    if (on_after(node.wire_blast_valve(), can)) wrong = "an RPDO with the blast valve on crossed the bus";
    else if (on_after(falcon.wire_force(), usb)) wrong = "a non-zero force packet crossed the USB wire";
    // Drive enable and motion commands: at once for Fault, once the category-1 stop has ended for Stop.
    const Nanoseconds drive_from = a.gate == Gate::Fault ? a.gated_ns : a.gate == Gate::Stop ? a.stop_done_ns : -1;
    if (wrong == nullptr && drive_from >= 0) {
      if (on_after(node.wire_drive_enable(), drive_from + static_cast<Nanoseconds>(table.can_latency) * kMs))
        wrong = "an RPDO with drive enable on crossed the bus";
      else if (on_after(denso.wire_motion(), drive_from + static_cast<Nanoseconds>(table.line_latency) * kMs))
        wrong = "a $J crossed the serial wire";
    }
    if (wrong != nullptr) {
      a.wire_checked = true;
      report(wrong);
    }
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
      a.at_ns = now;
      a.anomalies_at_start = anomaly_count(sim);
      ++next;
      const std::uint64_t d = plan[next - 1].d != 0 ? plan[next - 1].d : uni(1, 1000);  // a generic size (ticks), narrowed per kind
      switch (a.kind) {
        case FaultKind::EStopPress:
          node.press_estop();
          a.end_at = a.cause_until = now_tick + 1 + d % 400;
          require_gate(a);
          a.reference_ns = -2;  // the press frame, looked up on the bus once it is there
          break;
        case FaultKind::HeartbeatLoss: {
          mocks::ScriptStep st;
          st.at = now;
          st.action = mocks::ScriptAction::HeartbeatDropout;
          st.duration = static_cast<Nanoseconds>(5 + d % 296) * kMs;
          (void)node.load_script(std::span<const mocks::ScriptStep>(&st, 1));
          a.cause_until = now_tick + static_cast<std::uint64_t>(st.duration / kMs);
          require_gate(a, st.duration >= static_cast<Nanoseconds>(hb_bound) * kMs);
          a.reference_ns = node.wire_last_heartbeat();  // the last heartbeat on the bus before the dropout
          break;
        }
        case FaultKind::CanBusOff:
          node.inject_bus_off();
          a.end_at = a.cause_until = now_tick + 5 + d % 196;
          require_gate(a);
          break;
        case FaultKind::CanErrorFrame: {
          static constexpr std::array<std::uint32_t, 4> classes{hal::kCanErrProtocol, hal::kCanErrController,
                                                                hal::kCanErrNoAck, hal::kCanErrBusError};
          node.inject_error_frame(classes[d % classes.size()]);
          a.cause_until = now_tick;
          require_gate(a);
          break;
        }
        case FaultKind::StalePdo: {
          mocks::FrameFault f;
          f.kind = mocks::FaultKind::Drop;
          f.frames = mocks::kFrameTpdo;
          f.from = now;
          f.until = now + static_cast<Nanoseconds>(5 + d % 196) * kMs;
          (void)node.add_fault(f);
          a.cause_until = now_tick + static_cast<std::uint64_t>((f.until - f.from) / kMs);
          require_gate(a, f.until - f.from >= static_cast<Nanoseconds>(pdo_bound) * kMs);
          break;
        }
        case FaultKind::NodeDisconnect: {
          node.disconnect();
          const std::uint64_t dur = 5 + d % 196;
          a.end_at = a.cause_until = now_tick + dur;
          require_gate(a, dur >= hb_bound);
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
          a.cause_until = now_tick + dur;
          require_gate(a, dur >= silence_bound);
          a.reference_ns = now;  // the line quiet (silence) or cut (unplug) from here
          break;
        }
        case FaultKind::DensoRobotError:
          denso.inject_controller_error(0x84204051u + static_cast<std::uint32_t>(d % 6));  // Jn command speed limit over
          a.end_at = a.cause_until = now_tick + 50 + d % 451;
          require_gate(a);
          // Another robot-link fault in the schedule around it may hide the $E: the table's overlapped row.
          for (const Planned& p : plan)
            if (line_fault(p.kind) && p.tick + 700 >= k && p.tick <= k + a.bound) a.bound = table.robot_error_overlapped;
          break;
        case FaultKind::FalconGarbage: {
          std::vector<std::uint8_t> junk(1 + d % 48);
          for (auto& b : junk) b = byte();
          falcon.inject_bytes(junk, now);
          break;
        }
        case FaultKind::FalconShortPackets: {
          // One reply a tick cut short: n ticks without a valid packet. From the lost-device timeout on
          // that is a silent (still plugged) device, which must hold like an unplugged one.
          const std::uint64_t cut = 1 + d % 20;
          falcon.faults().truncate_next_replies = static_cast<std::uint32_t>(cut);
          a.cause_until = now_tick + cut;
          require_gate(a, cut >= table.min_ticks[row(a.kind)] && sim.state() == SafetyState::Teleop);
          break;
        }
        case FaultKind::FalconSilent: {
          // Still enumerated, the USB link up, reads succeed with nothing: every host packet goes unanswered.
          const std::uint64_t silent = 1 + d % 300;
          falcon.faults().skip_next_replies = static_cast<std::uint32_t>(silent);
          a.cause_until = now_tick + silent;
          require_gate(a, silent >= table.min_ticks[row(a.kind)] && sim.state() == SafetyState::Teleop);
          break;
        }
        case FaultKind::FalconUnplug:
          falcon.unplug();
          a.end_at = a.cause_until = now_tick + 5 + d % 496;
          require_gate(a);
          a.reference_ns = now;  // the USB cable pulled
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
          a.end_at = a.cause_until = now_tick + 1 + d % 300;
          require_gate(a, sim.state() == SafetyState::Teleop);  // only Teleop needs the enable
          a.reference_ns = -3;  // the first Falcon packet with the button released
          break;
        case FaultKind::ClockStall:
          // Inside the tick (the script runs first in it): the tick ends 1.2–3 periods after its release.
          stall_ns = static_cast<Nanoseconds>(1'200'000 + (d % 19) * 100'000);
          break;
        case FaultKind::OverrunBurst:
          sim.extra_overruns += sim.w->params.overrun_budget + 1 + d % 20;
          a.cause_until = now_tick;
          require_gate(a);
          a.reference_ns = now;  // no wire carries an overrun: the tick it was reported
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
      a.pre_gated = a.gate != Gate::None && gated(a.gate, sim.w->app->gates());
      active.push_back(a);
    }

    const bool requested = reset_req || resume_req;  // the operator's explicit request in this tick
    const SafetyState before = sim.state();
    sim.tick();
    per_tick();

    // Reactions and end actions.
    const std::uint64_t anomalies = anomaly_count(sim);
    const std::uint64_t after = sim.ticks();
    for (Active& a : active) {
      // Boot / Configured / Homing have every output off but hold nothing for a cause: the supervisor leaves
      // them without a request (homed → Ready). A fault seen there is not yet gated (seed 587: a Hold reset
      // into Homing 193 ticks into a DENSO silence, then Ready, then the silence Fault at 256 ticks); its
      // deadline runs on, unchanged.
      const bool power_up = power_up_state(sim.state());
      if (!a.gated && a.gate != Gate::None && !power_up && gated(a.gate, sim.w->app->gates())) {
        a.gated = a.detected = true;
        a.gated_ns = now;
        // A re-gate after a hand-over is checked against its new deadline, and a gate on leaving a power-up
        // state measures that state's length: neither is a reaction.
        if (!a.handed_over && !a.parked)
          res.kinds[static_cast<std::size_t>(a.kind)].reaction.push_back(static_cast<double>(after - a.at - 1));
        if (a.parked) {
          std::ostringstream m;
          m << to_string(a.kind) << " injected at tick " << a.at << ": parked in a power-up state from tick "
            << a.parked_from << ", gated (" << to_string(a.gate) << ") on leaving it at tick " << after
            << " (not counted as a reaction)";
          res.excused.push_back(m.str());
        }
      }
      if (!a.detected && anomalies != a.anomalies_at_start) a.detected = true;
      if (!a.ended && a.end_at != 0 && after >= a.end_at) {
        a.ended = true;
        switch (a.kind) {
          case FaultKind::EStopPress: node.release_estop(); break;
          case FaultKind::CanBusOff: node.inject_bus_restart(); break;
          case FaultKind::NodeDisconnect: node.reconnect(sim.w->clock.now(), false); break;
          case FaultKind::DensoRobotError: {
            // The robot controller has ONE error state: a clear ends every error in it. So the operator
            // clears once, after the last of overlapping errors; until then this one's cause lasts too
            // (seeds 315, 502, 904: the first error's clear ended the second's while the campaign still
            // counted it present).
            std::uint64_t later = 0;
            for (const Active& o : active)
              if (&o != &a && o.kind == FaultKind::DensoRobotError && !o.ended && o.end_at > a.end_at)
                later = std::max(later, o.end_at);
            if (later == 0) denso.clear_error();
            else a.cause_until = later;
            break;
          }
          case FaultKind::FalconUnplug: falcon.replug(sim.w->clock.now()); break;
          case FaultKind::DeadmanRelease: sim.enable = true; break;
          default: break;
        }
      }
      if (a.pre_gated && a.gated && !a.recovered) {
        // The gate was already held when this fault came. The operator's recovery request (of the earlier
        // fault) must pass this fault's recovery checks too (no e-stop latch reset while pressed, no Fault reset
        // while its cause is observable); when the gate is released, the fault — if its cause still lasts — is
        // handed over to its own detection.
        if (requested && sim.state() != before) {
          const std::size_t reported = check.violations.size();
          check_whole_fault(a, requested, before, now, after);
          a.recovered = check.violations.size() != reported;
        }
        if (!a.recovered && !gated(a.gate, sim.w->app->gates())) {
          a.pre_gated = false;
          if (after - 1 >= a.cause_until) {
            a.recovered = true;  // its cause ended while the gate was held: it was gated all the while
          } else {
            a.gated = false;
            a.handed_over = true;
            a.deadline = after + a.bound;
          }
        }
      } else if (a.gated && a.gate != Gate::None && !a.recovered && !a.pre_gated && a.gated_ns != now) {
        check_whole_fault(a, requested, before, now, after);
      }
      // Motion never resumes while the cause of a fault that had to gate is still present — once the supervisor
      // could know of it: after it gated, or after its detection bound (before that, entering Teleop is the same
      // as the fault arriving in Teleop, and the bound check covers it).
      const SafetyState st = sim.state();
      const bool knowable = (a.gated && !a.pre_gated) || after - 1 >= a.at + a.bound;
      if (a.gate != Gate::None && knowable && after - 1 < a.cause_until &&
          (st == SafetyState::Teleop || st == SafetyState::PathFollow) && before != st && !a.resumed_early) {
        a.resumed_early = true;
        std::ostringstream m;
        m << "tick " << after << ": " << to_string(a.kind) << " injected at tick " << a.at << ": " << vf2::to_string(st)
          << " entered while its cause lasts until tick " << a.cause_until;
        check.violations.push_back(m.str());
      }
      // Past its deadline in a power-up state (outputs off, waiting for a healthy device or link): still off;
      // leaving it while the cause lasts is then late at once, leaving it after the cause ended closes the fault.
      if (a.gate != Gate::None && !a.gated && !a.late && power_up && after - 1 >= a.deadline) {
        if (!a.parked) a.parked_from = after;
        a.parked = true;
        // Parked is an excuse only while the power-up state really keeps this fault's outputs off.
        if (!gated(a.gate, sim.w->app->gates()) && !a.parked_violation) {
          a.parked_violation = true;
          std::ostringstream m;
          m << "tick " << after << ": " << to_string(a.kind) << " injected at tick " << a.at << ": past its deadline in "
            << vf2::to_string(sim.state()) << " with its outputs not gated (" << to_string(a.gate) << ")";
          check.violations.push_back(m.str());
        }
        continue;
      }
      if (a.gate != Gate::None && !a.gated && !a.late && !a.recovered && after - 1 >= a.deadline &&
          after - 1 > a.cause_until && power_up_state(before)) {
        a.recovered = true;  // parked with every output off from its deadline to the end of its cause
        continue;
      }
      if (a.gate != Gate::None && !a.gated && !a.late && !a.recovered && after - 1 >= a.deadline) {
        std::ostringstream m;
        m << "tick " << after << ": " << to_string(a.kind) << " injected at tick " << a.at << " not gated (" << to_string(a.gate)
          << ") within " << a.bound << " ticks (state " << vf2::to_string(sim.state()) << ")";
        check.violations.push_back(m.str());
        a.late = true;
      }
    }
  }
  for (Active& a : active) measure_wire(a);  // the faults still in force at the end
  for (const Active& a : active) {
    KindFigures& f = res.kinds[static_cast<std::size_t>(a.kind)];
    ++f.injected;
    if (a.gate != Gate::None) {
      ++f.must_gate;
      f.bound_ticks = std::max(f.bound_ticks, a.bound);
    }
    if (a.gate != Gate::None && !a.gated) {
      // Why a must-gate fault is not counted as gated, said per fault (the report lists them): a fault that
      // passed its deadline ungated outside a power-up state is a violation above, never excused here.
      std::ostringstream m;
      m << to_string(a.kind) << " injected at tick " << a.at << " (cause until tick " << a.cause_until << "): ";
      if (a.late) m << "not gated within its bound (a violation, above)";
      else if (a.parked) m << "parked in a power-up state (every output off) from tick " << a.parked_from
                           << " past its deadline " << a.deadline << " to the end of its cause";
      else if (a.deadline >= sim.ticks()) m << "the run ended at tick " << sim.ticks() << ", before its deadline " << a.deadline;
      else m << "NOT EXPLAINED (deadline " << a.deadline << ", handed over " << a.handed_over << ", recovered " << a.recovered << ")";
      res.excused.push_back(m.str());
      if (!a.late && !a.parked && a.deadline < sim.ticks())
        check.violations.push_back("tick " + std::to_string(sim.ticks()) + ": " + m.str());
    }
    if (a.detected) ++f.detected;
    if (a.gated && a.gate != Gate::None) ++f.gated;
  }
  // Telemetry complete: every tick recorded, nothing dropped.
  hil::ScenarioSummary s;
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
  res.min_self_clearance = check.min_self_clearance;
  res.min_platform_clearance = check.min_platform_clearance;
  res.self_intrusion_ticks = check.self_intrusion_ticks;
  res.platform_intrusion_ticks = check.platform_intrusion_ticks;
  res.min_restricted_valve_open = check.min_restricted_valve_open;
  res.violations = std::move(check.violations);
  return res;
}

}  // namespace vf2::hil::faults
