#pragma once
// SafetyIoNode: the controller's side of the CANopen safety-I/O link, implementing hal::SafetyIo
// on any hal::CanChannel (SocketCAN on site, socketpair or the in-memory bus in tests).
//
//  * NMT master for one node: "start remote node" at activate and again (every
//    nmt_start_retry_ms) while the node's heartbeat says it is not operational — e.g. after it
//    rebooted (boot-up heartbeat 0x00).
//  * Heartbeat consumer for the node (0x700 + node_id, timeout node_heartbeat_timeout_ms) and
//    producer of the controller's own heartbeat (0x700 + controller_node_id, state operational),
//    so the node can drop its relays when the controller dies.
//  * TPDO1 consumer with staleness detection (tpdo_stale_timeout_ms), RPDO1 producer (outputs,
//    on change and every rpdo_period_ms), EMCY consumer (last one kept, active until 0x0000).
//  * Fail-safe: see hal/safety_io.hpp — any doubt reads as e-stop and latches a category 1 stop.
//
// Single-threaded: call configure/activate/poll/set_outputs/reset_latch from the safety-I/O
// thread only; the runtime publishes inputs() to the control thread through its lock-free buffer.
// No allocation after configure(); poll() handles at most kMaxFramesPerPoll frames.
#include <cstddef>

#include "vf2/config/safety_io_config.hpp"
#include "vf2/drivers/estop_can/fd_can_io.hpp"
#include "vf2/hal/can_channel.hpp"
#include "vf2/hal/canopen.hpp"
#include "vf2/hal/safety_io.hpp"

namespace vf2::drivers::estop_can {

struct SafetyIoCounters {
  std::uint32_t heartbeats_received = 0;
  std::uint32_t tpdos_received = 0;
  std::uint32_t emcys_received = 0;
  std::uint32_t error_frames = 0;
  std::uint32_t malformed_frames = 0;
  std::uint32_t node_boot_ups = 0;
  std::uint32_t nmt_starts_sent = 0;
  std::uint32_t heartbeats_sent = 0;
  std::uint32_t rpdos_sent = 0;
  std::uint32_t send_failures = 0;
  std::uint32_t stops_latched = 0;
  std::uint32_t resets = 0;
};

class SafetyIoNode final : public hal::SafetyIo {
 public:
  static constexpr std::size_t kMaxFramesPerPoll = 64;
  // Error classes subscribed: all but lost arbitration, which is normal bus behaviour
  // (another node won the arbitration), not a fault.
  static constexpr std::uint32_t kErrorMask = hal::kCanErrAllClasses & ~hal::kCanErrLostArbitration;

  SafetyIoNode(hal::CanChannel& channel, const config::SafetyIoConfig& config);

  hal::SafetyIoStatus configure() override;
  hal::SafetyIoStatus activate(hal::Nanoseconds now) override;
  hal::SafetyIoStatus deactivate(hal::Nanoseconds now) override;
  hal::SafetyIoStatus poll(hal::Nanoseconds now) override;
  [[nodiscard]] const hal::SafetyInputs& inputs() const override { return inputs_; }
  hal::SafetyIoStatus set_outputs(const hal::SafetyOutputRequest& request) override;
  [[nodiscard]] hal::canopen::DigitalOutputs commanded_outputs() const override { return commanded_; }
  hal::SafetyIoStatus reset_latch(hal::Nanoseconds now) override;
  [[nodiscard]] const char* last_error() const override { return error_.text; }

  [[nodiscard]] const SafetyIoCounters& counters() const { return counters_; }
  // When the current latch was set (valid while inputs().stop_latched).
  [[nodiscard]] hal::Nanoseconds latched_at() const { return latched_at_; }

 private:
  void handle(const hal::CanFrame& f, hal::Nanoseconds now);
  void malformed(const hal::CanFrame& f, hal::canopen::Error e);
  [[nodiscard]] std::uint32_t live_causes(hal::Nanoseconds now) const;
  void evaluate(hal::Nanoseconds now);
  void update_outputs(hal::Nanoseconds now);
  void send_due(hal::Nanoseconds now);
  bool send(const hal::CanFrame& f);
  void send_nmt_start(hal::Nanoseconds now);
  void send_rpdo(hal::Nanoseconds now);

  hal::CanChannel& channel_;
  config::SafetyIoConfig config_;
  bool configured_ = false;
  bool active_ = false;

  // Configuration in nanoseconds.
  hal::Nanoseconds hb_timeout_ = 0;
  hal::Nanoseconds own_hb_period_ = 0;
  hal::Nanoseconds stale_timeout_ = 0;
  hal::Nanoseconds rpdo_period_ = 0;
  hal::Nanoseconds nmt_retry_ = 0;
  hal::Nanoseconds cat1_stop_ = 0;

  // What was heard.
  bool heartbeat_seen_ = false;
  hal::Nanoseconds last_heartbeat_ = 0;
  hal::canopen::NmtState node_state_ = hal::canopen::NmtState::BootUp;
  bool tpdo_seen_ = false;
  hal::Nanoseconds last_tpdo_ = 0;
  hal::canopen::DigitalInputs last_inputs_{};
  bool emergency_active_ = false;
  std::uint32_t event_causes_ = 0;  // one-shot causes seen since the last poll (error/malformed frames)
  bool channel_fault_ = false;

  // Latch and outputs.
  bool stop_latched_ = true;
  hal::Nanoseconds latched_at_ = 0;
  bool drive_kept_during_stop_ = false;
  hal::SafetyOutputRequest request_{};
  hal::canopen::DigitalOutputs commanded_{};
  hal::canopen::DigitalOutputs last_sent_{};
  bool rpdo_sent_once_ = false;

  hal::Nanoseconds next_own_heartbeat_ = 0;
  hal::Nanoseconds next_rpdo_ = 0;
  hal::Nanoseconds last_nmt_start_ = 0;

  hal::SafetyInputs inputs_{};
  SafetyIoCounters counters_;
  ErrorText error_;
};

}  // namespace vf2::drivers::estop_can
