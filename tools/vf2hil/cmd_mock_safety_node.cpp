// vf2hil mock-safety-node [options] CMD…: the mock CANopen safety-I/O node (MockSafetyNode) in real time, on a
// socketpair whose other end CMD inherits as descriptor 3 (--fd N: as N) — so `vf2ctl estop --interface fd:3` can be tried
// on a machine without SocketCAN, over the same frames (struct can_frame) a CAN_RAW socket carries.
// With --with-controller a stand-in for vf2d's side of the bus runs too: NMT start, the controller's
// heartbeat (0x701) every 10 ms and RPDO1 asking for drive + blast valve while the node's inputs are healthy,
// turned off in the same millisecond the node reports the e-stop (a reference, not vf2d's measured reaction).
// --press-at / --release-at press and release the node's e-stop; --enable-at / --enable-off-at hold and release
// the node's enable switch (the operator's second dead-man, [safety_io] enable_switch_wired). At the end the
// RPDO1 outputs the node received (drive enable, blast valve: their edges in the node's clock) go to stderr as
// one line. Returns CMD's exit code.
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "exec_with_socketpair.hpp"
#include "hil_commands.hpp"
#include "vf2/tools/steady_ns.hpp"
#include "vf2/drivers/estop_can/socketpair_can_channel.hpp"
#include "vf2/hal/canopen.hpp"
#include "vf2/mocks/memory_can_bus.hpp"
#include "vf2/mocks/mock_safety_node.hpp"

namespace vf2hil {
namespace {

namespace co = vf2::hal::canopen;
using vf2::hal::Nanoseconds;

using vf2::tools::steady_ns;

struct Options {
  std::vector<std::string> exec;
  double press_at = -1.0;
  double release_at = -1.0;
  double enable_at = -1.0;      // the enable switch held from this time (s after start)
  double enable_off_at = -1.0;  // and released at this one
  bool with_controller = false;
  double controller_delay_ms = 0.0;  // the stand-in reacts to a press this much later (a negative control)
  int node_id = 16;
  int fd = 3;  // the command's descriptor for the bus
};

int run(const Options& opt) {
  const Spawned spawned = exec_with_socketpair(opt.exec, opt.fd, "vf2hil mock-safety-node");
  if (spawned.pid < 0) return opt.exec.empty() ? 2 : 1;
  const pid_t child = spawned.pid;
  vf2::drivers::estop_can::SocketpairCanChannel wire;
  (void)wire.adopt(spawned.mock_fd);

  // The node and the stand-in controller on one in-memory bus; a bridge endpoint forwards both ways.
  vf2::mocks::MemoryCanBus bus;
  auto& node_ep = bus.endpoint(0);
  auto& controller_ep = bus.endpoint(1);
  auto& bridge_ep = bus.endpoint(2);
  (void)node_ep.open();
  (void)controller_ep.open();
  (void)bridge_ep.open();
  vf2::mocks::MockSafetyNodeConfig cfg;
  cfg.node_id = static_cast<std::uint8_t>(opt.node_id);
  if (!opt.with_controller) cfg.controller_heartbeat_timeout = cfg.rpdo_timeout = 0;
  vf2::mocks::MockSafetyNode node(node_ep, cfg);
  const Nanoseconds start = steady_ns();
  node.power_on(0);
  bool started = false, pressed = false, released = false;
  Nanoseconds next_controller = 0;
  co::DigitalInputs inputs{};
  bool healthy_seen = false;  // what the stand-in acts on: the node's inputs, `controller_delay_ms` late on a press
  Nanoseconds press_seen_at = -1;
  int status = 0;
  while (true) {
    const pid_t done = ::waitpid(child, &status, WNOHANG);
    if (done == child) break;
    const Nanoseconds now = steady_ns() - start;
    if (opt.press_at >= 0 && !pressed && now >= static_cast<Nanoseconds>(opt.press_at * 1e9)) {
      node.press_estop();
      pressed = true;
    }
    if (opt.release_at >= 0 && !released && now >= static_cast<Nanoseconds>(opt.release_at * 1e9)) {
      node.release_estop();
      released = true;
    }
    const bool enable = opt.enable_at >= 0 && now >= static_cast<Nanoseconds>(opt.enable_at * 1e9) &&
                        !(opt.enable_off_at >= 0 && now >= static_cast<Nanoseconds>(opt.enable_off_at * 1e9));
    node.set_enable_switch(enable);
    node.step(now);
    vf2::hal::CanFrame f;
    bool inputs_changed = false;
    while (controller_ep.receive(f, 0) == vf2::hal::CanStatus::Ok) {
      co::DigitalInputs in;
      if (co::decode_tpdo1(f, cfg.node_id, in) == co::Error::Ok) {
        if (inputs.estop_chain_healthy && !in.estop_chain_healthy) press_seen_at = now;
        inputs_changed = !(in == inputs);
        inputs = in;
      }
    }
    const bool act_on_press =
        press_seen_at >= 0 && now >= press_seen_at + static_cast<Nanoseconds>(opt.controller_delay_ms * 1e6);
    const bool healthy = inputs.estop_chain_healthy || (press_seen_at >= 0 && !act_on_press);
    if (healthy != healthy_seen) inputs_changed = true;
    healthy_seen = healthy;
    if (act_on_press && inputs.estop_chain_healthy) press_seen_at = -1;  // released again
    if (opt.with_controller && (now >= next_controller || inputs_changed)) {
      if (!started) {
        if (co::encode_nmt(co::NmtCommand::Start, cfg.node_id, f) == co::Error::Ok) (void)controller_ep.send(f);
        started = true;
      }
      if (co::encode_heartbeat(cfg.controller_node_id, co::NmtState::Operational, f) == co::Error::Ok)
        (void)controller_ep.send(f);
      const co::DigitalOutputs out{healthy, healthy};
      if (co::encode_rpdo1(cfg.node_id, out, f) == co::Error::Ok) (void)controller_ep.send(f);
      if (now >= next_controller) next_controller = now + 10'000'000;
    }
    while (bridge_ep.receive(f, 0) == vf2::hal::CanStatus::Ok) (void)wire.send(f);
    while (wire.receive(f, 0) == vf2::hal::CanStatus::Ok) (void)bridge_ep.send(f);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  // What the node received on RPDO1, in its clock: where the controller's outputs stand, and their edges.
  auto edges = [](const vf2::mocks::WireSignal& w) {  // in time order: each edge is to the other level
    std::string t;
    const auto first_on = w.first_edge_to(true, 0).at, first_off = w.first_edge_to(false, 0).at;
    bool level = first_off == vf2::mocks::WireSignal::kNever || (first_on != vf2::mocks::WireSignal::kNever && first_on < first_off);
    for (Nanoseconds from = 0;; level = !level) {
      const auto e = w.first_edge_to(level, from);
      if (e.at == vf2::mocks::WireSignal::kNever) break;
      char b[48];
      std::snprintf(b, sizeof b, "%s%s@%.3f", t.empty() ? "" : " ", level ? "on" : "off", static_cast<double>(e.at) * 1e-9);
      t += b;
      from = e.at + 1;
    }
    return t.empty() ? std::string("never received") : t;
  };
  const auto& de = node.wire_drive_enable();
  const auto& bv = node.wire_blast_valve();
  std::fprintf(stderr, "vf2hil mock-safety-node: RPDO1 drive enable %s (edges: %s); blast valve %s (edges: %s)\n",
               !de.seen() ? "never received" : de.level() ? "on at the end" : "off at the end", edges(de).c_str(),
               !bv.seen() ? "never received" : bv.level() ? "on at the end" : "off at the end", edges(bv).c_str());
  return exit_code_of(status);
}

const Registrar reg([](CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand("mock-safety-node",
                                   "the mock CANopen safety node (real time) on a socketpair given to a command as fd 3 (--fd N)");
  c->add_option("--press-at", opt->press_at, "press the e-stop this many seconds after start");
  c->add_option("--release-at", opt->release_at, "release it");
  c->add_option("--enable-at", opt->enable_at, "hold the node's enable switch (the second dead-man) from this many seconds after start");
  c->add_option("--enable-off-at", opt->enable_off_at, "release the enable switch again");
  c->add_option("--controller-delay-ms", opt->controller_delay_ms,
                "the stand-in controller turns its outputs off this much after the press (a slow controller)");
  c->add_option("--node-id", opt->node_id, "the node's CANopen id")->check(CLI::Range(1, 127));
  c->add_option("--fd", opt->fd, "the command gets the bus as this descriptor (default 3; vf2d: [safety_io] interface = \"fd:N\")")
      ->check(CLI::Range(3, 1023));
  c->add_flag("--with-controller", opt->with_controller,
              "also run a stand-in controller (NMT start, heartbeat, RPDO1 following the e-stop)");
  // Everything after the options is the command, unparsed: `vf2hil mock-safety-node --with-controller
  // vf2ctl estop --interface fd:3 watch`.
  c->prefix_command();
  c->footer("The first argument that is not an option starts the command to run; it gets the bus as fd 3 (--fd N).");
  c->callback([c, opt, &exit_code] {
    opt->exec = c->remaining();
    exit_code = run(*opt);
  });
});

}  // namespace
}  // namespace vf2hil
