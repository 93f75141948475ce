#pragma once
// MockSafetyNode: a CANopen (CiA 301) safety-I/O node on any hal::CanChannel — the in-memory
// lockstep bus (vf2::mocks::MemoryCanBus) or the socketpair backend of drivers/estop_can.
//
// What it does, like the real node:
//  * NMT slave: boot-up heartbeat at power-on, then pre-operational; start / stop / enter
//    pre-operational / reset node / reset communication from the NMT master.
//  * Heartbeat producer (0x700 + id) in every state but boot-up.
//  * TPDO1 (0x180 + id) with its inputs in operational: on every change and on the event timer.
//  * RPDO1 (0x200 + id): drive enable and blast-valve enable requests.
//  * Its relays (relay_outputs()) follow the request only while it is operational, the
//    controller's heartbeat is alive, RPDO1 is fresh and the e-stop chain is closed; otherwise
//    they drop, with an EMCY (0x8130 heartbeat, 0x8250 RPDO timeout, 0x8210 PDO length).
//  * EMCY (0x080 + id) on those faults, on request, and 0x0000 when its errors are cleared.
// Scripted operator actions and faults run from a timed script or by direct calls; step(now)
// does the work of one tick and never blocks.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "vf2/hal/can_channel.hpp"
#include "vf2/hal/canopen.hpp"
#include "vf2/mocks/wire_signal.hpp"

namespace vf2::mocks {

struct MockSafetyNodeConfig {
  std::uint8_t node_id = 16;
  std::uint8_t controller_node_id = 1;
  hal::Nanoseconds heartbeat_period = 10 * hal::kNsPerMs;
  hal::Nanoseconds tpdo_event_timer = 10 * hal::kNsPerMs;
  hal::Nanoseconds controller_heartbeat_timeout = 30 * hal::kNsPerMs;  // 0 = not monitored
  hal::Nanoseconds rpdo_timeout = 50 * hal::kNsPerMs;                  // 0 = not monitored
};

// Which outgoing frames a fault applies to (bit mask).
enum FrameClass : std::uint8_t {
  kFrameHeartbeat = 0x01,
  kFrameTpdo = 0x02,
  kFrameEmcy = 0x04,
  kFrameAll = 0x07,
};

enum class FaultKind : std::uint8_t { Drop, Delay, Corrupt };
enum class Corruption : std::uint8_t {
  DlcShort,      // one byte fewer than the mapping (0 for a 1-byte PDO)
  DlcLong,       // one byte more
  ReservedBits,  // set bit 7 of data[0] (PDO reserved bit / heartbeat toggle bit)
  RemoteFlag,    // send it as an RTR frame
  WrongNode,     // COB-ID of node id + 1
};

// A fault on the node's outgoing frames while from <= now < until.
struct FrameFault {
  FaultKind kind = FaultKind::Drop;
  std::uint8_t frames = kFrameAll;
  hal::Nanoseconds from = 0;
  hal::Nanoseconds until = 0;
  hal::Nanoseconds delay = 0;                // FaultKind::Delay
  Corruption corruption = Corruption::DlcShort;  // FaultKind::Corrupt
};

enum class ScriptAction : std::uint8_t {
  PressEstop,
  ReleaseEstop,
  EnableSwitchOn,
  EnableSwitchOff,
  HeartbeatDropout,  // no heartbeats for `duration`
  Fault,             // add `fault` (its from/until are relative to `at`)
  ErrorFrame,        // the peer's controller reports error classes `error_classes`
  BusOff,            // the peer's controller reports bus-off
  BusRestart,        // ... and its restart
  Disconnect,        // cable pulled: nothing sent, everything received is lost
  Reconnect,         // cable back (reboot = true: the node also power-cycles)
  Emergency,         // send EMCY `emcy`
  PowerCycle,        // boot-up again
};

struct ScriptStep {
  hal::Nanoseconds at = 0;
  ScriptAction action = ScriptAction::PressEstop;
  hal::Nanoseconds duration = 0;
  std::uint32_t error_classes = 0;
  bool reboot = false;
  hal::canopen::Emergency emcy{};
  FrameFault fault{};
};

struct MockSafetyNodeCounters {
  std::uint32_t heartbeats_sent = 0;
  std::uint32_t tpdos_sent = 0;
  std::uint32_t emcys_sent = 0;
  std::uint32_t boot_ups_sent = 0;
  std::uint32_t nmt_received = 0;
  std::uint32_t rpdos_received = 0;
  std::uint32_t controller_heartbeats_received = 0;
  std::uint32_t malformed_received = 0;
  std::uint32_t frames_dropped = 0;
  std::uint32_t frames_delayed = 0;
  std::uint32_t frames_corrupted = 0;
  std::uint32_t frames_lost_disconnected = 0;
  std::uint32_t send_failures = 0;
};

class MockSafetyNode {
 public:
  static constexpr std::size_t kMaxScriptSteps = 64;
  static constexpr std::size_t kMaxFaults = 8;
  static constexpr std::size_t kMaxDelayed = 64;
  static constexpr std::size_t kMaxFramesPerStep = 64;

  MockSafetyNode(hal::CanChannel& channel, MockSafetyNodeConfig config);

  // Boot-up: sends the boot-up heartbeat and enters pre-operational.
  void power_on(hal::Nanoseconds now);
  // One tick: run due script steps, receive and act, check timeouts, send what is due.
  void step(hal::Nanoseconds now);

  // Script (set up before the run; steps may be given in any order). false = script full.
  bool load_script(std::span<const ScriptStep> steps);

  // Direct operator actions and faults.
  void press_estop() { estop_pressed_ = true; }
  void release_estop() { estop_pressed_ = false; }
  void set_enable_switch(bool held) { enable_switch_ = held; }
  bool add_fault(const FrameFault& f);
  void clear_faults() { fault_count_ = 0; }
  void inject_error_frame(std::uint32_t error_classes, std::uint8_t controller_status = 0);
  void inject_bus_off() { inject_error_frame(hal::kCanErrBusOff); }
  void inject_bus_restart() { inject_error_frame(hal::kCanErrRestarted); }
  void disconnect() { connected_ = false; }
  void reconnect(hal::Nanoseconds now, bool reboot);
  void send_emergency(hal::Nanoseconds now, const hal::canopen::Emergency& e);

  // Observation.
  [[nodiscard]] hal::canopen::NmtState nmt_state() const { return state_; }
  [[nodiscard]] hal::canopen::DigitalInputs inputs() const { return {!estop_pressed_, enable_switch_}; }
  [[nodiscard]] hal::canopen::DigitalOutputs requested_outputs() const { return requested_; }
  [[nodiscard]] hal::canopen::DigitalOutputs relay_outputs() const { return relays_; }
  [[nodiscard]] bool controller_heartbeat_alive() const { return controller_alive_; }
  [[nodiscard]] bool connected() const { return connected_; }
  [[nodiscard]] const MockSafetyNodeCounters& counters() const { return counters_; }
  [[nodiscard]] hal::Nanoseconds last_heartbeat_sent() const { return last_heartbeat_sent_; }
  [[nodiscard]] hal::Nanoseconds last_tpdo_sent() const { return last_tpdo_sent_; }
  [[nodiscard]] const MockSafetyNodeConfig& config() const { return config_; }

  // What crossed the bus, in the node's clock (the time of the step that sent / read the frame; the
  // node reads the bus once a step). TPDO1 as it went onto the bus: level = the e-stop chain open
  // (the "press frame" is its rising edge). RPDO1 as received: drive enable, blast valve, either.
  [[nodiscard]] const WireSignal& wire_estop_open() const { return tx_estop_open_; }
  [[nodiscard]] const WireSignal& wire_drive_enable() const { return rx_drive_enable_; }
  [[nodiscard]] const WireSignal& wire_blast_valve() const { return rx_blast_valve_; }
  [[nodiscard]] const WireSignal& wire_outputs_on() const { return rx_outputs_on_; }
  // Heartbeats as they went onto the bus (level always true: its edges are not the point, last_seen is).
  [[nodiscard]] hal::Nanoseconds wire_last_heartbeat() const { return wire_last_heartbeat_; }

 private:
  struct Delayed { hal::Nanoseconds due; hal::CanFrame frame; };

  void run_script(hal::Nanoseconds now);
  void receive_all(hal::Nanoseconds now);
  void handle(const hal::CanFrame& f, hal::Nanoseconds now);
  void enter(hal::canopen::NmtState s, hal::Nanoseconds now);
  void boot(hal::Nanoseconds now);
  void check_timeouts(hal::Nanoseconds now);
  void update_relays();
  void produce(hal::Nanoseconds now);
  void emit(const hal::CanFrame& f, std::uint8_t frame_class, hal::Nanoseconds now);
  void transmit(const hal::CanFrame& f, hal::Nanoseconds now);
  void flush_delayed(hal::Nanoseconds now);
  void raise_error(std::uint16_t code, hal::Nanoseconds now);
  void clear_error(std::uint16_t code, hal::Nanoseconds now);

  hal::CanChannel& channel_;
  MockSafetyNodeConfig config_;

  hal::canopen::NmtState state_ = hal::canopen::NmtState::BootUp;
  bool powered_ = false;
  bool connected_ = true;
  bool estop_pressed_ = false;
  bool enable_switch_ = false;

  hal::canopen::DigitalOutputs requested_{};
  hal::canopen::DigitalOutputs relays_{};
  bool controller_seen_ = false;
  bool controller_alive_ = false;
  hal::Nanoseconds last_controller_heartbeat_ = 0;
  bool rpdo_seen_ = false;
  bool rpdo_fresh_ = false;
  hal::Nanoseconds last_rpdo_ = 0;

  hal::Nanoseconds next_heartbeat_ = 0;
  hal::Nanoseconds next_tpdo_ = 0;
  hal::Nanoseconds last_heartbeat_sent_ = -1;
  hal::Nanoseconds last_tpdo_sent_ = -1;
  hal::canopen::DigitalInputs last_sent_inputs_{};
  bool tpdo_sent_once_ = false;

  // Active error codes (bit per code we raise) and the error register they imply.
  std::uint8_t active_errors_ = 0;

  std::array<ScriptStep, kMaxScriptSteps> script_{};
  std::size_t script_count_ = 0;
  std::size_t script_next_ = 0;
  std::array<FrameFault, kMaxFaults> faults_{};
  std::size_t fault_count_ = 0;
  std::array<Delayed, kMaxDelayed> delayed_{};
  std::size_t delayed_count_ = 0;

  MockSafetyNodeCounters counters_;

  hal::Nanoseconds last_step_ = 0;  // the clock of frames injected between steps
  WireSignal tx_estop_open_, rx_drive_enable_, rx_blast_valve_, rx_outputs_on_;
  hal::Nanoseconds wire_last_heartbeat_ = WireSignal::kNever;
};

}  // namespace vf2::mocks
