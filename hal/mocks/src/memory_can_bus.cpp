#include "vf2/mocks/memory_can_bus.hpp"

namespace vf2::mocks {

using hal::CanStatus;

MemoryCanBus::MemoryCanBus() {
  for (Endpoint& e : endpoints_) e.bus_ = this;
}

void MemoryCanBus::broadcast(const Endpoint& from, const hal::CanFrame& f) {
  for (Endpoint& e : endpoints_)
    if (&e != &from && e.open_) e.enqueue(f);
}

void MemoryCanBus::Endpoint::enqueue(const hal::CanFrame& f) {
  if (count_ == kQueueCapacity) {
    ++rx_overflows_;  // like a full socket receive buffer: the newest frame is lost
    return;
  }
  queue_[(head_ + count_) % kQueueCapacity] = f;
  ++count_;
}

CanStatus MemoryCanBus::Endpoint::open() {
  open_ = true;
  head_ = 0;
  count_ = 0;
  filter_.reset_bus_state();
  last_error_ = "no error";
  return CanStatus::Ok;
}

void MemoryCanBus::Endpoint::close() {
  open_ = false;
  count_ = 0;
}

CanStatus MemoryCanBus::Endpoint::send(const hal::CanFrame& frame) {
  if (!open_) {
    last_error_ = "send on a closed in-memory CAN endpoint";
    return CanStatus::NotOpen;
  }
  if (!hal::can_frame_valid(frame)) {
    ++stats_.tx_failed;
    last_error_ = "send: malformed frame (dlc > 8 or identifier out of range)";
    return CanStatus::InvalidArgument;
  }
  if (filter_.bus_state() == hal::CanBusState::BusOff && !frame.error()) {
    ++stats_.tx_failed;
    last_error_ = "send: the controller is bus-off";
    return CanStatus::BusOff;
  }
  ++stats_.tx_frames;
  bus_->broadcast(*this, frame);
  return CanStatus::Ok;
}

CanStatus MemoryCanBus::Endpoint::receive(hal::CanFrame& out, hal::Nanoseconds /*timeout*/) {
  if (!open_) {
    last_error_ = "receive on a closed in-memory CAN endpoint";
    return CanStatus::NotOpen;
  }
  while (count_ > 0) {
    const hal::CanFrame f = queue_[head_];
    head_ = (head_ + 1) % kQueueCapacity;
    --count_;
    if (filter_.admit(f, stats_) == hal::CanSoftwareFilter::Verdict::Deliver) {
      out = f;
      return CanStatus::Ok;
    }
  }
  return CanStatus::Timeout;
}

CanStatus MemoryCanBus::Endpoint::set_filters(std::span<const hal::CanFilter> filters) {
  const CanStatus s = filter_.set_filters(filters);
  if (s != CanStatus::Ok) last_error_ = "set_filters: more than kCanMaxFilters filters";
  return s;
}

CanStatus MemoryCanBus::Endpoint::set_error_mask(std::uint32_t error_classes) {
  filter_.set_error_mask(error_classes);
  return CanStatus::Ok;
}

}  // namespace vf2::mocks
