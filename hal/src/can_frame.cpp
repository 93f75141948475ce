#include <cstdio>

#include "vf2/hal/can_channel.hpp"

namespace vf2::hal {

bool can_frame_valid(const CanFrame& f) {
  if ((f.flags & ~(kCanFlagExtended | kCanFlagRemote | kCanFlagError)) != 0) return false;
  if (f.dlc > kCanMaxDlc) return false;
  if (f.error()) return f.dlc == kCanErrorFrameDlc && (f.id & ~kCanErrAllClasses) == 0 && !f.remote();
  const std::uint32_t id_mask = f.extended() ? kCanExtendedIdMask : kCanStandardIdMask;
  return (f.id & ~id_mask) == 0;
}

bool can_filter_matches(const CanFilter& filter, const CanFrame& f) {
  if (f.error()) return false;  // error frames go through the error mask, never the filters
  if (filter.extended != f.extended()) return false;
  if (f.remote() && !filter.remote) return false;
  return (f.id & filter.mask) == (filter.id & filter.mask);
}

CanBusState next_bus_state(CanBusState current, const CanFrame& error_frame) {
  if (!error_frame.error()) return current;
  const std::uint32_t classes = error_frame.id;
  if ((classes & kCanErrBusOff) != 0) return CanBusState::BusOff;
  if ((classes & kCanErrRestarted) != 0) return CanBusState::ErrorActive;
  if ((classes & kCanErrController) != 0) {
    const std::uint8_t ctrl = error_frame.data[1];
    if ((ctrl & (kCanCtrlRxPassive | kCanCtrlTxPassive)) != 0) return CanBusState::ErrorPassive;
    if ((ctrl & (kCanCtrlRxWarning | kCanCtrlTxWarning)) != 0) return CanBusState::ErrorWarning;
    if ((ctrl & kCanCtrlActive) != 0) return CanBusState::ErrorActive;
  }
  return current;  // protocol/ack/transceiver errors alone do not move the state
}

CanFrame make_error_frame(std::uint32_t error_classes, std::uint8_t controller_status) {
  CanFrame f;
  f.id = error_classes & kCanErrAllClasses;
  f.flags = kCanFlagError;
  f.dlc = kCanErrorFrameDlc;
  if (controller_status != 0) {
    f.id |= kCanErrController;
    f.data[1] = controller_status;
  }
  return f;
}

const char* describe_error_frame(const CanFrame& f, char* buf, std::size_t size) {
  if (size == 0) return buf;
  buf[0] = '\0';
  if (!f.error()) {
    std::snprintf(buf, size, "not an error frame");
    return buf;
  }
  struct Name { std::uint32_t bit; const char* text; };
  static constexpr Name kNames[] = {
      {kCanErrBusOff, "bus-off"},
      {kCanErrRestarted, "controller restarted"},
      {kCanErrController, "controller problem"},
      {kCanErrProtocol, "protocol violation"},
      {kCanErrTransceiver, "transceiver problem"},
      {kCanErrNoAck, "no ACK on transmission"},
      {kCanErrBusError, "bus error"},
      {kCanErrTxTimeout, "transmit timeout"},
      {kCanErrLostArbitration, "lost arbitration"},
  };
  std::size_t used = 0;
  auto append = [&](const char* text) {
    if (used + 1 >= size) return;
    const int n = std::snprintf(buf + used, size - used, "%s%s", used == 0 ? "" : ", ", text);
    if (n > 0) used += static_cast<std::size_t>(n);
    if (used >= size) used = size - 1;
  };
  for (const Name& n : kNames) {
    if ((f.id & n.bit) == 0) continue;
    append(n.text);
    if (n.bit == kCanErrController && used + 1 < size) {
      const std::uint8_t c = f.data[1];
      const char* state = (c & (kCanCtrlRxPassive | kCanCtrlTxPassive))   ? "error-passive"
                          : (c & (kCanCtrlRxWarning | kCanCtrlTxWarning)) ? "error-warning"
                          : (c & kCanCtrlActive)                          ? "back to error-active"
                                                                          : "";
      const bool overflow = (c & (kCanCtrlRxOverflow | kCanCtrlTxOverflow)) != 0;
      if (*state != '\0' || overflow) {
        const int w = std::snprintf(buf + used, size - used, " (%s%s%s)", state,
                                    (*state != '\0' && overflow) ? ", " : "", overflow ? "buffer overflow" : "");
        if (w > 0) used += static_cast<std::size_t>(w);
        if (used >= size) used = size - 1;
      }
    }
  }
  if (used == 0) append("error frame without a known class");
  return buf;
}

CanSoftwareFilter::CanSoftwareFilter() {
  // A fresh kernel CAN_RAW socket receives every data frame: one filter with mask 0 per format.
  filters_[0] = CanFilter{0, 0, false, true};
  filters_[1] = CanFilter{0, 0, true, true};
  filter_count_ = 2;
}

CanStatus CanSoftwareFilter::set_filters(std::span<const CanFilter> filters) {
  if (filters.size() > kCanMaxFilters) return CanStatus::InvalidArgument;
  for (std::size_t i = 0; i < filters.size(); ++i) filters_[i] = filters[i];
  filter_count_ = filters.size();
  return CanStatus::Ok;
}

CanSoftwareFilter::Verdict CanSoftwareFilter::admit(const CanFrame& f, CanChannelStats& stats) {
  if (!can_frame_valid(f)) {
    ++stats.rx_malformed;
    return Verdict::Drop;
  }
  if (f.error()) {
    bus_state_ = next_bus_state(bus_state_, f);
    if ((f.id & error_mask_) == 0) return Verdict::Drop;
    ++stats.rx_error_frames;
    return Verdict::Deliver;
  }
  if (bus_state_ == CanBusState::BusOff) {  // a bus-off controller hears nothing
    ++stats.rx_lost_bus_off;
    return Verdict::Drop;
  }
  for (std::size_t i = 0; i < filter_count_; ++i) {
    if (can_filter_matches(filters_[i], f)) {
      ++stats.rx_frames;
      return Verdict::Deliver;
    }
  }
  ++stats.rx_filtered;
  return Verdict::Drop;
}

}  // namespace vf2::hal
