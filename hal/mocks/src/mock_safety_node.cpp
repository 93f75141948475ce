#include "vf2/mocks/mock_safety_node.hpp"

namespace vf2::mocks {

namespace co = hal::canopen;
using hal::CanFrame;
using hal::Nanoseconds;

namespace {
// Bits of MockSafetyNode::active_errors_, one per error the node raises by itself.
constexpr std::uint8_t kErrHeartbeat = 0x01;  // 0x8130
constexpr std::uint8_t kErrRpdoTimeout = 0x02;  // 0x8250
constexpr std::uint8_t kErrPdoLength = 0x04;  // 0x8210

std::uint8_t error_bit(std::uint16_t code) {
  switch (code) {
    case co::kEmcyHeartbeat: return kErrHeartbeat;
    case co::kEmcyRpdoTimeout: return kErrRpdoTimeout;
    case co::kEmcyPdoLength: return kErrPdoLength;
    default: return 0;
  }
}
}  // namespace

MockSafetyNode::MockSafetyNode(hal::CanChannel& channel, MockSafetyNodeConfig config)
    : channel_(channel), config_(config) {}

bool MockSafetyNode::load_script(std::span<const ScriptStep> steps) {
  if (steps.size() > kMaxScriptSteps) return false;
  script_count_ = 0;
  script_next_ = 0;
  for (const ScriptStep& s : steps) {
    // Insertion keeps steps with equal times in the order given.
    std::size_t i = script_count_++;
    while (i > 0 && script_[i - 1].at > s.at) {
      script_[i] = script_[i - 1];
      --i;
    }
    script_[i] = s;
  }
  return true;
}

bool MockSafetyNode::add_fault(const FrameFault& f) {
  if (fault_count_ == kMaxFaults) return false;
  faults_[fault_count_++] = f;
  return true;
}

void MockSafetyNode::power_on(Nanoseconds now) {
  powered_ = true;
  boot(now);
}

void MockSafetyNode::boot(Nanoseconds now) {
  state_ = co::NmtState::BootUp;
  requested_ = {};
  relays_ = {};
  controller_seen_ = false;
  controller_alive_ = false;
  rpdo_seen_ = false;
  rpdo_fresh_ = false;
  active_errors_ = 0;
  tpdo_sent_once_ = false;
  CanFrame f;
  if (co::encode_heartbeat(config_.node_id, co::NmtState::BootUp, f) == co::Error::Ok) {
    ++counters_.boot_ups_sent;
    emit(f, kFrameHeartbeat, now);
  }
  state_ = co::NmtState::PreOperational;
  next_heartbeat_ = now + config_.heartbeat_period;
}

void MockSafetyNode::reconnect(Nanoseconds now, bool reboot) {
  connected_ = true;
  if (reboot) boot(now);
}

void MockSafetyNode::inject_error_frame(std::uint32_t error_classes, std::uint8_t controller_status) {
  transmit(hal::make_error_frame(error_classes, controller_status), last_step_);
}

void MockSafetyNode::send_emergency(Nanoseconds now, const co::Emergency& e) {
  if (!powered_ || state_ == co::NmtState::Stopped || state_ == co::NmtState::BootUp) return;
  CanFrame f;
  if (co::encode_emcy(config_.node_id, e, f) != co::Error::Ok) return;
  ++counters_.emcys_sent;
  emit(f, kFrameEmcy, now);
}

void MockSafetyNode::raise_error(std::uint16_t code, Nanoseconds now) {
  const std::uint8_t bit = error_bit(code);
  if ((active_errors_ & bit) != 0) return;
  active_errors_ = static_cast<std::uint8_t>(active_errors_ | bit);
  co::Emergency e;
  e.error_code = code;
  e.error_register = co::kErrRegGeneric | co::kErrRegCommunication;
  send_emergency(now, e);
}

void MockSafetyNode::clear_error(std::uint16_t code, Nanoseconds now) {
  const std::uint8_t bit = error_bit(code);
  if ((active_errors_ & bit) == 0) return;
  active_errors_ = static_cast<std::uint8_t>(active_errors_ & ~bit);
  if (active_errors_ == 0) send_emergency(now, co::Emergency{});  // 0x0000: errors reset
}

void MockSafetyNode::step(Nanoseconds now) {
  last_step_ = now;
  run_script(now);
  flush_delayed(now);
  receive_all(now);
  if (!powered_) return;
  check_timeouts(now);
  update_relays();
  produce(now);
}

void MockSafetyNode::run_script(Nanoseconds now) {
  while (script_next_ < script_count_ && script_[script_next_].at <= now) {
    const ScriptStep& s = script_[script_next_++];
    switch (s.action) {
      case ScriptAction::PressEstop: press_estop(); break;
      case ScriptAction::ReleaseEstop: release_estop(); break;
      case ScriptAction::EnableSwitchOn: set_enable_switch(true); break;
      case ScriptAction::EnableSwitchOff: set_enable_switch(false); break;
      case ScriptAction::HeartbeatDropout:
        add_fault(FrameFault{FaultKind::Drop, kFrameHeartbeat, s.at, s.at + s.duration, 0, Corruption::DlcShort});
        break;
      case ScriptAction::Fault: {
        FrameFault f = s.fault;
        f.from += s.at;
        f.until += s.at;
        add_fault(f);
        break;
      }
      case ScriptAction::ErrorFrame: inject_error_frame(s.error_classes); break;
      case ScriptAction::BusOff: inject_bus_off(); break;
      case ScriptAction::BusRestart: inject_bus_restart(); break;
      case ScriptAction::Disconnect: disconnect(); break;
      case ScriptAction::Reconnect: reconnect(now, s.reboot); break;
      case ScriptAction::Emergency: send_emergency(now, s.emcy); break;
      case ScriptAction::PowerCycle: power_on(now); break;
    }
  }
}

void MockSafetyNode::receive_all(Nanoseconds now) {
  if (!channel_.is_open()) return;
  for (std::size_t i = 0; i < kMaxFramesPerStep; ++i) {
    CanFrame f;
    if (channel_.receive(f, 0) != hal::CanStatus::Ok) return;
    if (!connected_ || !powered_) {
      ++counters_.frames_lost_disconnected;
      continue;
    }
    handle(f, now);
  }
}

void MockSafetyNode::handle(const CanFrame& f, Nanoseconds now) {
  switch (co::classify(f)) {
    case co::FrameKind::Nmt: {
      co::NmtMessage m;
      if (co::decode_nmt(f, m) != co::Error::Ok) {
        ++counters_.malformed_received;
        return;
      }
      if (m.node_id != 0 && m.node_id != config_.node_id) return;
      ++counters_.nmt_received;
      switch (m.command) {
        case co::NmtCommand::Start: enter(co::NmtState::Operational, now); break;
        case co::NmtCommand::Stop: enter(co::NmtState::Stopped, now); break;
        case co::NmtCommand::EnterPreOperational: enter(co::NmtState::PreOperational, now); break;
        case co::NmtCommand::ResetNode:
        case co::NmtCommand::ResetCommunication: boot(now); break;
      }
      return;
    }
    case co::FrameKind::Heartbeat: {
      if (co::node_of(f) != config_.controller_node_id) return;
      co::NmtState s;
      if (co::decode_heartbeat(f, config_.controller_node_id, s) != co::Error::Ok) {
        ++counters_.malformed_received;
        return;
      }
      ++counters_.controller_heartbeats_received;
      controller_seen_ = true;
      last_controller_heartbeat_ = now;
      return;
    }
    case co::FrameKind::Rpdo1: {
      if (co::node_of(f) != config_.node_id || state_ != co::NmtState::Operational) return;
      co::DigitalOutputs out;
      if (co::decode_rpdo1(f, config_.node_id, out) != co::Error::Ok) {
        ++counters_.malformed_received;
        raise_error(co::kEmcyPdoLength, now);
        return;
      }
      ++counters_.rpdos_received;
      clear_error(co::kEmcyPdoLength, now);
      requested_ = out;
      rx_drive_enable_.observe(out.drive_enable, now);
      rx_blast_valve_.observe(out.blast_valve_enable, now);
      rx_outputs_on_.observe(out.drive_enable || out.blast_valve_enable, now);
      rpdo_seen_ = true;
      last_rpdo_ = now;
      return;
    }
    default: return;  // not for us
  }
}

void MockSafetyNode::enter(co::NmtState s, Nanoseconds now) {
  if (s == state_) return;
  state_ = s;
  if (s != co::NmtState::Operational) {
    requested_ = {};
    rpdo_seen_ = false;
  } else {
    tpdo_sent_once_ = false;  // entering operational sends TPDO1 at once
  }
  (void)now;
}

void MockSafetyNode::check_timeouts(Nanoseconds now) {
  if (config_.controller_heartbeat_timeout <= 0) {
    controller_alive_ = true;
  } else {
    const bool was_alive = controller_alive_;
    controller_alive_ = controller_seen_ && now - last_controller_heartbeat_ <= config_.controller_heartbeat_timeout;
    if (controller_seen_ && !controller_alive_) raise_error(co::kEmcyHeartbeat, now);
    if (controller_alive_ && !was_alive) clear_error(co::kEmcyHeartbeat, now);
  }
  if (config_.rpdo_timeout <= 0) {
    rpdo_fresh_ = rpdo_seen_;
  } else {
    const bool was_fresh = rpdo_fresh_;
    rpdo_fresh_ = rpdo_seen_ && now - last_rpdo_ <= config_.rpdo_timeout;
    if (rpdo_seen_ && !rpdo_fresh_ && state_ == co::NmtState::Operational) raise_error(co::kEmcyRpdoTimeout, now);
    if (rpdo_fresh_ && !was_fresh) clear_error(co::kEmcyRpdoTimeout, now);
  }
}

void MockSafetyNode::update_relays() {
  const bool allowed = state_ == co::NmtState::Operational && controller_alive_ && rpdo_fresh_ && !estop_pressed_;
  relays_ = allowed ? requested_ : co::DigitalOutputs{};
}

void MockSafetyNode::produce(Nanoseconds now) {
  if (state_ == co::NmtState::BootUp) return;
  if (now >= next_heartbeat_) {
    CanFrame f;
    if (co::encode_heartbeat(config_.node_id, state_, f) == co::Error::Ok) {
      ++counters_.heartbeats_sent;
      last_heartbeat_sent_ = now;
      emit(f, kFrameHeartbeat, now);
    }
    next_heartbeat_ += config_.heartbeat_period;
    if (next_heartbeat_ <= now) next_heartbeat_ = now + config_.heartbeat_period;  // fell behind: no burst
  }
  if (state_ != co::NmtState::Operational) return;
  const co::DigitalInputs in = inputs();
  if (!tpdo_sent_once_ || !(in == last_sent_inputs_) || now >= next_tpdo_) {
    CanFrame f;
    if (co::encode_tpdo1(config_.node_id, in, f) == co::Error::Ok) {
      ++counters_.tpdos_sent;
      last_tpdo_sent_ = now;
      emit(f, kFrameTpdo, now);
    }
    last_sent_inputs_ = in;
    tpdo_sent_once_ = true;
    next_tpdo_ = now + config_.tpdo_event_timer;  // the event timer restarts on every transmission
  }
}

void MockSafetyNode::emit(const CanFrame& original, std::uint8_t frame_class, Nanoseconds now) {
  if (!connected_) {
    ++counters_.frames_lost_disconnected;
    return;
  }
  CanFrame f = original;
  Nanoseconds delay = 0;
  for (std::size_t i = 0; i < fault_count_; ++i) {
    const FrameFault& fault = faults_[i];
    if ((fault.frames & frame_class) == 0 || now < fault.from || now >= fault.until) continue;
    switch (fault.kind) {
      case FaultKind::Drop: ++counters_.frames_dropped; return;
      case FaultKind::Delay: delay = fault.delay > delay ? fault.delay : delay; break;
      case FaultKind::Corrupt:
        ++counters_.frames_corrupted;
        switch (fault.corruption) {
          case Corruption::DlcShort: f.dlc = f.dlc > 0 ? static_cast<std::uint8_t>(f.dlc - 1) : 0; break;
          case Corruption::DlcLong:
            f.dlc = f.dlc < hal::kCanMaxDlc ? static_cast<std::uint8_t>(f.dlc + 1) : static_cast<std::uint8_t>(f.dlc - 1);
            break;
          case Corruption::ReservedBits: f.data[0] = static_cast<std::uint8_t>(f.data[0] | 0x80u); break;
          case Corruption::RemoteFlag: f.flags = static_cast<std::uint8_t>(f.flags | hal::kCanFlagRemote); break;
          case Corruption::WrongNode:
            f.id = config_.node_id < co::kMaxNodeId ? f.id + 1 : f.id - 1;
            break;
        }
        break;
    }
  }
  if (delay > 0) {
    if (delayed_count_ == kMaxDelayed) {
      ++counters_.frames_dropped;  // the delay line is full: the frame is lost
      return;
    }
    ++counters_.frames_delayed;
    delayed_[delayed_count_++] = Delayed{now + delay, f};
    return;
  }
  transmit(f, now);
}

void MockSafetyNode::flush_delayed(Nanoseconds now) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < delayed_count_; ++i) {
    if (delayed_[i].due <= now) {
      if (connected_) transmit(delayed_[i].frame, now);
      else ++counters_.frames_lost_disconnected;
    } else {
      delayed_[kept++] = delayed_[i];
    }
  }
  delayed_count_ = kept;
}

void MockSafetyNode::transmit(const CanFrame& f, Nanoseconds now) {
  if (!channel_.is_open() || channel_.send(f) != hal::CanStatus::Ok) {
    ++counters_.send_failures;
    return;
  }
  // On the bus: timestamp what the figures are measured from (a corrupted frame carries nothing).
  if (co::classify(f) == co::FrameKind::Tpdo1) {
    co::DigitalInputs in;
    if (co::decode_tpdo1(f, config_.node_id, in) == co::Error::Ok) tx_estop_open_.observe(!in.estop_chain_healthy, now);
  } else if (co::classify(f) == co::FrameKind::Heartbeat && co::node_of(f) == config_.node_id) {
    wire_last_heartbeat_ = now;
  }
}

}  // namespace vf2::mocks
