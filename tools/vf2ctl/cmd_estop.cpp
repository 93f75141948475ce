// vf2ctl estop --interface can0 [watch | press-test]: the safety-I/O node as the bus shows it, before the
// daemon is trusted with it. Listen-only: it sends nothing (so it can run beside vf2d).
//   watch       every heartbeat state change, input change (TPDO1), EMCY, NMT command and output request
//               of the controller (RPDO1), time-stamped; at the end the measured heartbeat period
//   press-test  waits for the e-stop press to appear in the node's inputs, then measures on the bus the
//               time until the controller's RPDO1 turns drive enable and blast valve off
// `--interface fd:N` takes an inherited socketpair end instead of SocketCAN (tests and HIL on machines
// without CAN: `vf2hil mock-safety-node --exec vf2ctl estop --interface fd:3 …`).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "vf2/config/reader.hpp"
#include "vf2/drivers/estop_can/socketcan_channel.hpp"
#include "vf2/drivers/estop_can/socketpair_can_channel.hpp"
#include "vf2/hal/canopen.hpp"
#include "vf2/tools/json_out.hpp"
#include "vf2/tools/steady_ns.hpp"

namespace vf2ctl {
namespace {

namespace co = vf2::hal::canopen;
using vf2::hal::Nanoseconds;
using vf2::tools::Json;
using vf2::tools::rounded;

using vf2::tools::steady_ns;

struct Options {
  std::string interface = "can0";
  int node_id = 16;
  double seconds = 5.0;
  double bound_ms = 20.0;
  bool json = false;
};

std::unique_ptr<vf2::hal::CanChannel> open_channel(const std::string& interface, std::string& why) {
  if (interface.rfind("fd:", 0) == 0) {
    auto ch = std::make_unique<vf2::drivers::estop_can::SocketpairCanChannel>();
    int fd = -1;
    try {
      fd = std::stoi(interface.substr(3));
    } catch (const std::exception&) {
      why = "fd:N needs a descriptor number";
      return nullptr;
    }
    if (!ch->adopt(fd)) {
      why = ch->last_error();
      return nullptr;
    }
    return ch;
  }
  auto ch = std::make_unique<vf2::drivers::estop_can::SocketCanChannel>(interface);
  if (ch->open() != vf2::hal::CanStatus::Ok) {
    why = ch->last_error();
    return nullptr;
  }
  return ch;
}

std::string inputs_text(const co::DigitalInputs& in) {
  return std::string("e-stop chain ") + (in.estop_chain_healthy ? "closed" : "OPEN (pressed)") + ", enable switch " +
         (in.enable_switch ? "held" : "released");
}
std::string outputs_text(const co::DigitalOutputs& o) {
  return std::string("drive ") + (o.drive_enable ? "on" : "off") + ", blast valve " + (o.blast_valve_enable ? "on" : "off");
}
std::string hex4(unsigned v) {
  char b[8];
  std::snprintf(b, sizeof b, "%04X", v);
  return b;
}

// What the bus showed, kept for the summary.
struct Watch {
  std::optional<co::NmtState> state;
  std::optional<co::DigitalInputs> inputs;
  std::optional<co::DigitalOutputs> outputs;
  std::vector<Nanoseconds> heartbeat_at;
  std::uint64_t tpdos = 0, rpdos = 0, emcys = 0, nmts = 0, malformed = 0, other = 0;
  std::vector<std::string> events;
};

// Reads until `until` (or `stop` returns true after a frame); records and prints every change.
template <typename Stop>
void listen(vf2::hal::CanChannel& ch, std::uint8_t node, Nanoseconds start, Nanoseconds until, bool print, Watch& w,
            Stop&& stop) {
  vf2::hal::CanFrame f;
  while (steady_ns() < until) {
    const auto st = ch.receive(f, std::min<Nanoseconds>(until - steady_ns(), 10'000'000));
    if (st == vf2::hal::CanStatus::Timeout) continue;
    if (st != vf2::hal::CanStatus::Ok) {
      w.events.push_back("bus: " + std::string(ch.last_error()));
      if (print) std::printf("bus: %s\n", ch.last_error());
      return;
    }
    const Nanoseconds now = steady_ns();
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "+%.3f s", static_cast<double>(now - start) * 1e-9);
    std::string event;
    switch (co::classify(f)) {
      case co::FrameKind::Heartbeat: {
        co::NmtState s{};
        if (co::node_of(f) != node) { ++w.other; break; }
        if (co::decode_heartbeat(f, node, s) != co::Error::Ok) { ++w.malformed; break; }
        w.heartbeat_at.push_back(now);
        if (!w.state || *w.state != s) event = "heartbeat node " + std::to_string(node) + ": " + co::to_string(s);
        w.state = s;
        break;
      }
      case co::FrameKind::Tpdo1: {
        co::DigitalInputs in;
        if (co::node_of(f) != node) { ++w.other; break; }
        if (co::decode_tpdo1(f, node, in) != co::Error::Ok) { ++w.malformed; break; }
        ++w.tpdos;
        if (!w.inputs || !(*w.inputs == in)) event = "inputs (TPDO1): " + inputs_text(in);
        w.inputs = in;
        break;
      }
      case co::FrameKind::Rpdo1: {
        co::DigitalOutputs o;
        if (co::node_of(f) != node) { ++w.other; break; }
        if (co::decode_rpdo1(f, node, o) != co::Error::Ok) { ++w.malformed; break; }
        ++w.rpdos;
        if (!w.outputs || !(*w.outputs == o)) event = "outputs requested by the controller (RPDO1): " + outputs_text(o);
        w.outputs = o;
        break;
      }
      case co::FrameKind::Emcy: {
        co::Emergency e;
        if (co::node_of(f) != node) { ++w.other; break; }
        if (co::decode_emcy(f, node, e) != co::Error::Ok) { ++w.malformed; break; }
        ++w.emcys;
        event = "EMCY 0x" + hex4(e.error_code) + " " + co::describe_emcy_code(e.error_code);
        break;
      }
      case co::FrameKind::Nmt: {
        co::NmtMessage m;
        if (co::decode_nmt(f, m) != co::Error::Ok) { ++w.malformed; break; }
        ++w.nmts;
        event = std::string("NMT ") + co::to_string(m.command) + " to " + (m.node_id == 0 ? "all nodes" : "node " + std::to_string(m.node_id));
        break;
      }
      case co::FrameKind::Other: ++w.other; break;
    }
    if (!event.empty()) {
      w.events.push_back(std::string(stamp) + "  " + event);
      if (print) {
        std::printf("%s  %s\n", stamp, event.c_str());
        std::fflush(stdout);
      }
    }
    if (stop(f, now)) return;
  }
}

double median_period_ms(const std::vector<Nanoseconds>& at) {
  if (at.size() < 2) return -1.0;
  std::vector<double> d;
  for (std::size_t i = 1; i < at.size(); ++i) d.push_back(static_cast<double>(at[i] - at[i - 1]) / 1e6);
  std::sort(d.begin(), d.end());
  return d[d.size() / 2];
}

int run_watch(const Options& opt) {
  std::string why;
  auto ch = open_channel(opt.interface, why);
  if (!ch) {
    std::fprintf(stderr, "vf2ctl estop: cannot open %s: %s\n", opt.interface.c_str(), why.c_str());
    return kExitFailed;
  }
  Watch w;
  const Nanoseconds start = steady_ns();
  listen(*ch, static_cast<std::uint8_t>(opt.node_id), start, start + static_cast<Nanoseconds>(opt.seconds * 1e9), !opt.json,
         w, [](const vf2::hal::CanFrame&, Nanoseconds) { return false; });
  const double period = median_period_ms(w.heartbeat_at);
  const bool alive = !w.heartbeat_at.empty();
  if (opt.json) {
    Json doc;
    doc["interface"] = opt.interface;
    doc["node_id"] = opt.node_id;
    doc["seconds"] = opt.seconds;
    doc["heartbeats"] = w.heartbeat_at.size();
    doc["heartbeat_period_ms"] = period < 0 ? Json(nullptr) : Json(rounded(period, 3));
    doc["nmt_state"] = w.state ? Json(co::to_string(*w.state)) : Json(nullptr);
    doc["inputs"] = w.inputs ? Json{{"estop_chain_closed", w.inputs->estop_chain_healthy}, {"enable_switch", w.inputs->enable_switch}}
                             : Json(nullptr);
    doc["outputs_requested"] = w.outputs ? Json{{"drive_enable", w.outputs->drive_enable},
                                                {"blast_valve_enable", w.outputs->blast_valve_enable}}
                                         : Json(nullptr);
    doc["tpdos"] = w.tpdos;
    doc["rpdos"] = w.rpdos;
    doc["emcys"] = w.emcys;
    doc["malformed"] = w.malformed;
    doc["events"] = w.events;
    std::puts(vf2::tools::json_text(doc).c_str());
  } else {
    std::printf("node %d over %s s: %zu heartbeats (period %s), %llu TPDO1, %llu RPDO1, %llu EMCY, %llu malformed\n",
                opt.node_id, vf2::config::echo_number(opt.seconds).c_str(), w.heartbeat_at.size(),
                period < 0 ? "not measured" : (vf2::config::echo_number(rounded(period, 3)) + " ms").c_str(),
                static_cast<unsigned long long>(w.tpdos), static_cast<unsigned long long>(w.rpdos),
                static_cast<unsigned long long>(w.emcys), static_cast<unsigned long long>(w.malformed));
    if (!alive)
      std::printf("no heartbeat from node %d: check the node id, the bit rate, the wiring and the termination\n", opt.node_id);
  }
  return alive ? kExitOk : kExitFailed;
}

int run_press_test(const Options& opt) {
  std::string why;
  auto ch = open_channel(opt.interface, why);
  if (!ch) {
    std::fprintf(stderr, "vf2ctl estop: cannot open %s: %s\n", opt.interface.c_str(), why.c_str());
    return kExitFailed;
  }
  const auto node = static_cast<std::uint8_t>(opt.node_id);
  if (!opt.json) {
    std::printf("press the e-stop now (waiting up to %s s)\n", vf2::config::echo_number(opt.seconds).c_str());
    std::fflush(stdout);
  }
  Watch w;
  const Nanoseconds start = steady_ns();
  std::optional<Nanoseconds> pressed_at;
  std::optional<bool> outputs_on_at_press;
  listen(*ch, node, start, start + static_cast<Nanoseconds>(opt.seconds * 1e9), !opt.json, w,
         [&](const vf2::hal::CanFrame&, Nanoseconds now) {
           if (w.inputs && !w.inputs->estop_chain_healthy) {
             pressed_at = now;
             outputs_on_at_press = w.outputs && (w.outputs->drive_enable || w.outputs->blast_valve_enable);
             return true;
           }
           return false;
         });
  std::optional<double> off_ms;
  if (pressed_at && *outputs_on_at_press) {
    listen(*ch, node, start, *pressed_at + 1'000'000'000, !opt.json, w, [&](const vf2::hal::CanFrame&, Nanoseconds now) {
      if (w.outputs && !w.outputs->drive_enable && !w.outputs->blast_valve_enable) {
        off_ms = static_cast<double>(now - *pressed_at) / 1e6;
        return true;
      }
      return false;
    });
  }
  std::string verdict;
  bool ok = false;
  if (!pressed_at) verdict = "no press seen in the node's inputs (TPDO1): nothing measured";
  else if (!*outputs_on_at_press)
    verdict = "the controller's outputs were already off at the press (no RPDO1 with drive or blast on): nothing measured; arm the robot (Teleop) and repeat";
  else if (!off_ms) verdict = "the controller's outputs did NOT go off within 1 s of the press";
  else {
    ok = *off_ms <= opt.bound_ms;
    verdict = "outputs off on the bus " + vf2::config::echo_number(rounded(*off_ms, 3)) + " ms after the node reported the press (" +
              (ok ? "within " : "beyond ") + vf2::config::echo_number(opt.bound_ms) + " ms)";
  }
  if (opt.json) {
    Json doc;
    doc["interface"] = opt.interface;
    doc["node_id"] = opt.node_id;
    doc["press_seen"] = pressed_at.has_value();
    doc["outputs_on_at_press"] = outputs_on_at_press ? Json(*outputs_on_at_press) : Json(nullptr);
    doc["outputs_off_ms"] = off_ms ? Json(rounded(*off_ms, 3)) : Json(nullptr);
    doc["bound_ms"] = opt.bound_ms;
    doc["ok"] = ok;
    doc["verdict"] = verdict;
    doc["events"] = w.events;
    std::puts(vf2::tools::json_text(doc).c_str());
  } else {
    std::printf("%s\n", verdict.c_str());
    std::printf("(the bus shows the node's report of the press, not the button itself: the node's own input delay is not in this figure)\n");
  }
  return ok ? kExitOk : kExitFailed;
}

const Registrar reg([](CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<Options>();
  CLI::App* e = app.add_subcommand("estop", "watch the safety-I/O node on the bus; measure an e-stop press (listen-only)");
  e->require_subcommand(1);
  e->add_option("--interface", opt->interface, "SocketCAN interface (default can0), or fd:N for an inherited socketpair end");
  e->add_option("--node-id", opt->node_id, "CANopen node id of the safety-I/O node")->check(CLI::Range(1, 127));
  e->add_option("--seconds", opt->seconds, "how long to watch / wait for the press")->check(CLI::Range(0.1, 3600.0));
  e->add_flag("--json", opt->json, "machine-readable output");
  e->add_subcommand("watch", "heartbeat, inputs, EMCY, NMT and the controller's output requests, live")
      ->callback([opt, &exit_code] { exit_code = run_watch(*opt); });
  CLI::App* p = e->add_subcommand("press-test", "press the e-stop: time on the bus until the controller's outputs are off");
  p->add_option("--bound-ms", opt->bound_ms, "pass when the outputs are off within this long (default 20)");
  p->callback([opt, &exit_code] { exit_code = run_press_test(*opt); });
});

}  // namespace
}  // namespace vf2ctl
