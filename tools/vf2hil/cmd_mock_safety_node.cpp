// vf2hil mock-safety-node [options] CMD…: the mock CANopen safety-I/O node (MockSafetyNode) in real time, on a
// socketpair whose other end CMD inherits as descriptor 3 (--fd N: as N) — so `vf2ctl estop --interface fd:3` can be tried
// on a machine without SocketCAN, over the same frames (struct can_frame) a CAN_RAW socket carries.
// With --with-controller a stand-in for vf2d's side of the bus runs too: NMT start, the controller's
// heartbeat (0x701) every 10 ms and RPDO1 asking for drive + blast valve while the node's inputs are healthy,
// turned off in the same millisecond the node reports the e-stop (a reference, not vf2d's measured reaction).
// --press-at / --release-at press and release the node's e-stop. Returns CMD's exit code.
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
  return exit_code_of(status);
}

const Registrar reg([](CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand("mock-safety-node",
                                   "the mock CANopen safety node (real time) on a socketpair given to a command as fd 3 (--fd N)");
  c->add_option("--press-at", opt->press_at, "press the e-stop this many seconds after start");
  c->add_option("--release-at", opt->release_at, "release it");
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
