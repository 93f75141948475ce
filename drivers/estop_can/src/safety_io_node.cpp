#include "vf2/drivers/estop_can/safety_io_node.hpp"
#include "vf2/core/mutation.hpp"

#include <cstdio>

namespace vf2::drivers::estop_can {

namespace co = hal::canopen;
using hal::CanFrame;
using hal::Nanoseconds;
using hal::SafetyIoStatus;

namespace {
constexpr Nanoseconds ms(std::int64_t v) { return v * hal::kNsPerMs; }
}  // namespace

SafetyIoNode::SafetyIoNode(hal::CanChannel& channel, const config::SafetyIoConfig& config)
    : channel_(channel), config_(config) {}

SafetyIoStatus SafetyIoNode::configure() {
  configured_ = false;
  const config::SafetyIoConfig& c = config_;
  const char* bad = nullptr;
  if (!co::valid_node_id(c.node_id)) bad = "node_id must be 1..127";
  else if (!co::valid_node_id(c.controller_node_id)) bad = "controller_node_id must be 1..127";
  else if (c.node_id == c.controller_node_id) bad = "controller_node_id must differ from node_id";
  else if (c.node_heartbeat_period_ms <= 0 || c.controller_heartbeat_period_ms <= 0 || c.tpdo_event_timer_ms <= 0 ||
           c.rpdo_period_ms <= 0 || c.nmt_start_retry_ms <= 0 || c.category1_stop_ms < 0)
    bad = "periods must be > 0 ms (category1_stop_ms >= 0)";
  else if (c.node_heartbeat_timeout_ms <= c.node_heartbeat_period_ms)
    bad = "node_heartbeat_timeout_ms must be longer than node_heartbeat_period_ms";
  else if (c.tpdo_stale_timeout_ms <= c.tpdo_event_timer_ms)
    bad = "tpdo_stale_timeout_ms must be longer than tpdo_event_timer_ms";
  if (bad != nullptr) {
    std::snprintf(error_.text, sizeof error_.text, "safety I/O configuration refused: %s", bad);
    return SafetyIoStatus::InvalidConfig;
  }
  hb_timeout_ = ms(c.node_heartbeat_timeout_ms);
  own_hb_period_ = ms(c.controller_heartbeat_period_ms);
  stale_timeout_ = ms(c.tpdo_stale_timeout_ms);
  rpdo_period_ = ms(c.rpdo_period_ms);
  nmt_retry_ = ms(c.nmt_start_retry_ms);
  cat1_stop_ = ms(c.category1_stop_ms);

  if (const hal::CanStatus s = channel_.open(); s != hal::CanStatus::Ok) {
    std::snprintf(error_.text, sizeof error_.text, "safety I/O: opening the CAN channel failed (%s): %s",
                  hal::to_string(s), channel_.last_error());
    return SafetyIoStatus::ChannelError;
  }
  // Exactly the node's heartbeat, TPDO1 and EMCY. Remote frames are let through on purpose: an
  // RTR on one of these COB-IDs is a misconfigured bus, and the decoder rejects it loudly.
  const std::uint32_t id = c.node_id;
  const hal::CanFilter filters[] = {
      {co::kCobHeartbeatBase + id, hal::kCanStandardIdMask, false, true},
      {co::kCobTpdo1Base + id, hal::kCanStandardIdMask, false, true},
      {co::kCobEmcyBase + id, hal::kCanStandardIdMask, false, true},
  };
  if (channel_.set_filters(filters) != hal::CanStatus::Ok || channel_.set_error_mask(kErrorMask) != hal::CanStatus::Ok) {
    std::snprintf(error_.text, sizeof error_.text, "safety I/O: setting CAN filters failed: %s",
                  channel_.last_error());
    return SafetyIoStatus::ChannelError;
  }
  configured_ = true;
  error_.set("no error");
  return SafetyIoStatus::Ok;
}

SafetyIoStatus SafetyIoNode::activate(Nanoseconds now) {
  if (!configured_) return SafetyIoStatus::NotConfigured;
  active_ = true;
  heartbeat_seen_ = false;
  node_state_ = co::NmtState::BootUp;
  tpdo_seen_ = false;
  emergency_active_ = false;
  event_causes_ = 0;
  channel_fault_ = false;
  // Power-up is a stop: nothing moves until the operator resets (IEC 60204-1 restart rule).
  stop_latched_ = true;
  latched_at_ = now;
  drive_kept_during_stop_ = false;
  request_ = {};
  commanded_ = {};
  rpdo_sent_once_ = false;
  inputs_ = hal::SafetyInputs{};
  inputs_.latched_causes = hal::kCauseNotActive;
  next_own_heartbeat_ = now;
  next_rpdo_ = now;
  send_nmt_start(now);
  evaluate(now);
  send_due(now);
  return channel_fault_ ? SafetyIoStatus::ChannelError : SafetyIoStatus::Ok;
}

SafetyIoStatus SafetyIoNode::deactivate(Nanoseconds now) {
  if (!active_) return SafetyIoStatus::NotActive;
  request_ = {};
  commanded_ = {};
  if (channel_.is_open()) send_rpdo(now);
  active_ = false;
  inputs_.causes = hal::kCauseNotActive;
  inputs_.latched_causes |= hal::kCauseNotActive;
  inputs_.estop = true;
  inputs_.stop_latched = stop_latched_ = true;
  inputs_.estop_chain_healthy = false;
  inputs_.enable_switch = false;
  inputs_.node_heartbeat_healthy = false;
  inputs_.inputs_stale = true;
  inputs_.stamp = now;
  return SafetyIoStatus::Ok;
}

SafetyIoStatus SafetyIoNode::poll(Nanoseconds now) {
  if (!active_) return SafetyIoStatus::NotActive;
  channel_fault_ = false;
  std::size_t handled = 0;
  for (; handled < kMaxFramesPerPoll; ++handled) {
    CanFrame f;
    const hal::CanStatus s = channel_.receive(f, 0);
    if (s == hal::CanStatus::Ok) {
      handle(f, now);
      continue;
    }
    if (s != hal::CanStatus::Timeout) {
      channel_fault_ = true;
      std::snprintf(error_.text, sizeof error_.text, "safety I/O: CAN receive failed (%s): %s", hal::to_string(s),
                    channel_.last_error());
    }
    break;
  }
  if (handled == kMaxFramesPerPoll) {
    // More of the node's frames in one tick than a CAN bus can carry: a babbling node or a stalled
    // thread. A backlog would be read as fresh although it is old, so this is a fault.
    channel_fault_ = true;
    std::snprintf(error_.text, sizeof error_.text,
                  "safety I/O: more than %zu frames from node %u in one poll (babbling node or stalled poll)",
                  kMaxFramesPerPoll, config_.node_id);
  }
  evaluate(now);
  update_outputs(now);
  send_due(now);
  if (channel_fault_) {
    evaluate(now);  // a send that failed just now counts in this very poll
    update_outputs(now);
    return SafetyIoStatus::ChannelError;
  }
  return SafetyIoStatus::Ok;
}

void SafetyIoNode::handle(const CanFrame& f, Nanoseconds now) {
  if (f.error()) {
    ++counters_.error_frames;
    event_causes_ |= hal::kCauseErrorFrame;
    char what[160];
    std::snprintf(error_.text, sizeof error_.text, "safety I/O: CAN error frame: %s",
                  hal::describe_error_frame(f, what, sizeof what));
    return;
  }
  const co::FrameKind kind = co::classify(f);
  // The filters pass only the node's COB-IDs; a backend without filters may bring others: not ours.
  if (f.extended() || co::node_of(f) != config_.node_id) return;
  switch (kind) {
    case co::FrameKind::Heartbeat: {
      co::NmtState state;
      if (const co::Error e = co::decode_heartbeat(f, config_.node_id, state); e != co::Error::Ok) {
        malformed(f, e);
        return;
      }
      ++counters_.heartbeats_received;
      heartbeat_seen_ = true;
      last_heartbeat_ = now;
      node_state_ = state;
      if (state == co::NmtState::BootUp) {
        // The node (re)booted: it is pre-operational with its relays off. Start it again at once.
        ++counters_.node_boot_ups;
        tpdo_seen_ = false;
        send_nmt_start(now);
      }
      return;
    }
    case co::FrameKind::Tpdo1: {
      co::DigitalInputs in;
      if (const co::Error e = co::decode_tpdo1(f, config_.node_id, in); e != co::Error::Ok) {
        malformed(f, e);
        return;
      }
      ++counters_.tpdos_received;
      tpdo_seen_ = true;
      last_tpdo_ = now;
      last_inputs_ = in;
      return;
    }
    case co::FrameKind::Emcy: {
      co::Emergency e;
      if (const co::Error err = co::decode_emcy(f, config_.node_id, e); err != co::Error::Ok) {
        malformed(f, err);
        return;
      }
      ++counters_.emcys_received;
      inputs_.has_emcy = true;
      inputs_.last_emcy = e;
      inputs_.last_emcy_stamp = now;
      ++inputs_.emcy_count;
      emergency_active_ = !e.is_reset();
      if (emergency_active_) inputs_.last_emcy_error = e;
      if (emergency_active_)
        std::snprintf(error_.text, sizeof error_.text,
                      "safety I/O: node %u emergency 0x%04X (%s), error register 0x%02X", config_.node_id,
                      e.error_code, co::describe_emcy_code(e.error_code), e.error_register);
      return;
    }
    default: return;
  }
}

void SafetyIoNode::malformed(const CanFrame& f, co::Error e) {
  ++counters_.malformed_frames;
  event_causes_ |= hal::kCauseMalformedFrame;
  std::snprintf(error_.text, sizeof error_.text,
                "safety I/O: rejected frame id 0x%03X dlc %u%s%s from node %u: %s", f.id, f.dlc,
                f.remote() ? " RTR" : "", f.extended() ? " EFF" : "", config_.node_id, co::to_string(e));
}

std::uint32_t SafetyIoNode::live_causes(Nanoseconds now) const {
  std::uint32_t c = 0;
  const bool heartbeat_ok = heartbeat_seen_ && now - last_heartbeat_ <= hb_timeout_ * (VF2_MUTANT(20) ? 2 : 1);
  if (!heartbeat_ok) c |= hal::kCauseNoHeartbeat;
  if (node_state_ != co::NmtState::Operational) c |= hal::kCauseNodeNotOperational;
  if (!tpdo_seen_) c |= hal::kCauseNoInputs;
  else if (now - last_tpdo_ > stale_timeout_ && !VF2_MUTANT(21)) c |= hal::kCauseInputsStale;
  else if (!last_inputs_.estop_chain_healthy) c |= hal::kCauseEstopPressed;
  if (channel_.bus_state() == hal::CanBusState::BusOff && !VF2_MUTANT(22)) c |= hal::kCauseBusOff;
  if (emergency_active_) c |= hal::kCauseEmergency;
  if (channel_fault_ || !channel_.is_open()) c |= hal::kCauseChannelFault;
  return c;
}

void SafetyIoNode::evaluate(Nanoseconds now) {
  const std::uint32_t causes = live_causes(now) | event_causes_;
  event_causes_ = 0;
  if (causes != 0 && !stop_latched_) {
    stop_latched_ = true;
    latched_at_ = now;
    drive_kept_during_stop_ = commanded_.drive_enable;
    ++counters_.stops_latched;
  }
  // A node that is not operational has its outputs off: during a stop, drive enable may only be
  // kept, never re-asserted, so it stays off from here on.
  if ((causes & hal::kCauseNodeNotOperational) != 0) drive_kept_during_stop_ = false;
  const bool fresh = (causes & (hal::kCauseNoInputs | hal::kCauseInputsStale)) == 0;
  inputs_.stamp = now;
  inputs_.estop_chain_healthy = fresh && last_inputs_.estop_chain_healthy;
  inputs_.enable_switch = fresh && last_inputs_.enable_switch;
  inputs_.node_heartbeat_healthy = (causes & (hal::kCauseNoHeartbeat | hal::kCauseNodeNotOperational)) == 0;
  inputs_.inputs_stale = !fresh;
  inputs_.bus_state = channel_.bus_state();
  inputs_.node_state = node_state_;
  inputs_.causes = causes;
  inputs_.latched_causes |= causes;
  inputs_.bus_fault = (inputs_.latched_causes & (hal::kCauseBusOff | hal::kCauseErrorFrame)) != 0 ||
                      inputs_.bus_state == hal::CanBusState::BusOff;
  inputs_.stop_latched = stop_latched_;
  inputs_.estop = causes != 0 || stop_latched_;
}

void SafetyIoNode::update_outputs(Nanoseconds now) {
  if (!active_) {
    commanded_ = {};
    return;
  }
  if (!stop_latched_) {
    commanded_.drive_enable = request_.drive_enable;
    commanded_.blast_valve_enable = request_.blast_valve_enable;
    return;
  }
  // Category 1 stop: the blast valve closes at once; drive power stays only while the runtime
  // still asks for it to brake under control, and never longer than category1_stop_ms.
  commanded_.blast_valve_enable = VF2_MUTANT(23) && request_.blast_valve_enable;
  drive_kept_during_stop_ = drive_kept_during_stop_ && request_.drive_enable && now - latched_at_ < cat1_stop_;
  commanded_.drive_enable = drive_kept_during_stop_;
}

bool SafetyIoNode::send(const CanFrame& f) {
  const hal::CanStatus s = channel_.send(f);
  if (s == hal::CanStatus::Ok) return true;
  ++counters_.send_failures;
  // Bus-off and a full queue are seen through the bus state and the node's own watchdogs; a
  // channel that is gone is a fault of ours.
  if (s == hal::CanStatus::NotOpen || s == hal::CanStatus::Disconnected || s == hal::CanStatus::SystemError) {
    channel_fault_ = true;
    std::snprintf(error_.text, sizeof error_.text, "safety I/O: CAN send failed (%s): %s", hal::to_string(s),
                  channel_.last_error());
  }
  return false;
}

void SafetyIoNode::send_nmt_start(Nanoseconds now) {
  CanFrame f;
  if (co::encode_nmt(co::NmtCommand::Start, config_.node_id, f) != co::Error::Ok) return;
  last_nmt_start_ = now;
  if (send(f)) ++counters_.nmt_starts_sent;
}

void SafetyIoNode::send_rpdo(Nanoseconds now) {
  CanFrame f;
  if (co::encode_rpdo1(config_.node_id, commanded_, f) != co::Error::Ok) return;
  if (send(f)) ++counters_.rpdos_sent;
  last_sent_ = commanded_;
  rpdo_sent_once_ = true;
  next_rpdo_ = now + rpdo_period_;
}

void SafetyIoNode::send_due(Nanoseconds now) {
  if (now >= next_own_heartbeat_) {
    CanFrame f;
    if (co::encode_heartbeat(config_.controller_node_id, co::NmtState::Operational, f) == co::Error::Ok && send(f))
      ++counters_.heartbeats_sent;
    next_own_heartbeat_ += own_hb_period_;
    if (next_own_heartbeat_ <= now) next_own_heartbeat_ = now + own_hb_period_;  // fell behind: no burst
  }
  if (!rpdo_sent_once_ || !(commanded_ == last_sent_) || now >= next_rpdo_) send_rpdo(now);
  const bool node_running = heartbeat_seen_ && node_state_ == co::NmtState::Operational &&
                            now - last_heartbeat_ <= hb_timeout_;
  if (!node_running && now - last_nmt_start_ >= nmt_retry_) send_nmt_start(now);
}

SafetyIoStatus SafetyIoNode::set_outputs(const hal::SafetyOutputRequest& request) {
  request_ = request;
  return active_ ? SafetyIoStatus::Ok : SafetyIoStatus::NotActive;
}

SafetyIoStatus SafetyIoNode::reset_latch(Nanoseconds now) {
  if (!active_) return SafetyIoStatus::NotActive;
  const std::uint32_t causes = live_causes(now);
  if (causes != 0) {
    char why[256];
    std::snprintf(error_.text, sizeof error_.text, "reset refused: %s",
                  hal::describe_causes(causes, why, sizeof why));
    return SafetyIoStatus::ResetRefused;
  }
  if (request_.drive_enable || request_.blast_valve_enable) {
    // A reset must never restart the machine by itself (IEC 60204-1, 9.2.5.4.2).
    error_.set("reset refused: outputs are still requested on; request them off before the reset");
    return SafetyIoStatus::ResetRefused;
  }
  stop_latched_ = false;
  drive_kept_during_stop_ = false;
  inputs_.latched_causes = 0;
  ++counters_.resets;
  evaluate(now);
  return SafetyIoStatus::Ok;
}

}  // namespace vf2::drivers::estop_can
