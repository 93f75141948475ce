// In-memory null-modem pair for lockstep tests (see byte_stream.hpp).
#include "vf2/hal/byte_stream.hpp"

namespace vf2::hal {

StreamError MemoryBytePipe::End::open() {
  if (!pipe_.connected_) {
    detail_ = "memory pipe disconnected";
    return StreamError::OpenFailed;
  }
  open_ = true;
  detail_ = "";
  return StreamError::Ok;
}

IoResult MemoryBytePipe::End::read(std::span<std::uint8_t> buf, Nanoseconds /*timeout: lockstep never waits*/) {
  if (!open_) return {0, StreamError::NotOpen};
  if (!pipe_.connected_) {
    detail_ = "memory pipe disconnected";
    return {0, StreamError::Disconnected};
  }
  auto& fifo = host_ ? pipe_.to_host_ : pipe_.to_device_;
  return {fifo.pop(buf), StreamError::Ok};
}

IoResult MemoryBytePipe::End::write(std::span<const std::uint8_t> data, Nanoseconds /*timeout*/) {
  if (!open_) return {0, StreamError::NotOpen};
  if (!pipe_.connected_) {
    detail_ = "memory pipe disconnected";
    return {0, StreamError::Disconnected};
  }
  auto& fifo = host_ ? pipe_.to_device_ : pipe_.to_host_;
  return {fifo.push(data), StreamError::Ok};
}

void MemoryBytePipe::End::discard_input() { (host_ ? pipe_.to_host_ : pipe_.to_device_).clear(); }

void MemoryBytePipe::set_connected(bool connected) {
  connected_ = connected;
  if (!connected) {  // whatever was on the cable is lost
    to_device_.clear();
    to_host_.clear();
  }
}

}  // namespace vf2::hal
