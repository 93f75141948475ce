#pragma once
// An in-memory CAN bus for lockstep simulation: up to four endpoints, each a hal::CanChannel.
// A frame sent on one open endpoint is queued, in send order, at every other open endpoint
// (CAN is a broadcast bus) and goes through that endpoint's filters, error mask and bus state
// like a kernel socket (hal::CanSoftwareFilter). Nothing waits: receive() returns Timeout at
// once when the queue is empty, so a run is a pure function of the calls made — deterministic.
//
// Test hook: an endpoint may send an error frame; the others receive it as if their own CAN
// controller had reported it (that is how a mock injects error frames and bus-off).
#include <array>
#include <cstddef>

#include "vf2/hal/can_channel.hpp"

namespace vf2::mocks {

class MemoryCanBus {
 public:
  static constexpr std::size_t kMaxEndpoints = 4;
  static constexpr std::size_t kQueueCapacity = 256;

  class Endpoint final : public hal::CanChannel {
   public:
    hal::CanStatus open() override;
    void close() override;
    [[nodiscard]] bool is_open() const override { return open_; }
    hal::CanStatus send(const hal::CanFrame& frame) override;
    hal::CanStatus receive(hal::CanFrame& out, hal::Nanoseconds timeout) override;
    hal::CanStatus set_filters(std::span<const hal::CanFilter> filters) override;
    hal::CanStatus set_error_mask(std::uint32_t error_classes) override;
    [[nodiscard]] hal::CanBusState bus_state() const override { return filter_.bus_state(); }
    [[nodiscard]] const hal::CanChannelStats& stats() const override { return stats_; }
    [[nodiscard]] const char* last_error() const override { return last_error_; }
    // Frames lost because this endpoint's receive queue was full.
    [[nodiscard]] std::uint64_t rx_overflows() const { return rx_overflows_; }
    [[nodiscard]] std::size_t pending() const { return count_; }

   private:
    friend class MemoryCanBus;
    void enqueue(const hal::CanFrame& f);

    MemoryCanBus* bus_ = nullptr;
    bool open_ = false;
    std::array<hal::CanFrame, kQueueCapacity> queue_{};
    std::size_t head_ = 0;
    std::size_t count_ = 0;
    std::uint64_t rx_overflows_ = 0;
    hal::CanSoftwareFilter filter_;
    hal::CanChannelStats stats_;
    const char* last_error_ = "no error";
  };

  MemoryCanBus();
  MemoryCanBus(const MemoryCanBus&) = delete;
  MemoryCanBus& operator=(const MemoryCanBus&) = delete;

  [[nodiscard]] Endpoint& endpoint(std::size_t index) { return endpoints_[index % kMaxEndpoints]; }

 private:
  void broadcast(const Endpoint& from, const hal::CanFrame& f);
  std::array<Endpoint, kMaxEndpoints> endpoints_;
};

}  // namespace vf2::mocks
