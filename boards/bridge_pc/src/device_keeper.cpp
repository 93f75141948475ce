#include "vf2/boards/device_keeper.hpp"

#include <chrono>

namespace vf2::boards {

// --- the task's side: the transports the drivers hold ---

hal::StreamError KeptByteStream::open() {
  if (!held_) held_ = handover_.take();
  return held_ ? hal::StreamError::Ok : hal::StreamError::OpenFailed;
}
void KeptByteStream::close() {
  if (!held_) return;
  held_ = false;
  handover_.give_back();
}
hal::IoResult KeptByteStream::read(std::span<std::uint8_t> buf, hal::Nanoseconds timeout) {
  if (!held_) return {0, hal::StreamError::NotOpen};
  return real_.read(buf, timeout);
}
hal::IoResult KeptByteStream::write(std::span<const std::uint8_t> data, hal::Nanoseconds timeout) {
  if (!held_) return {0, hal::StreamError::NotOpen};
  return real_.write(data, timeout);
}
void KeptByteStream::discard_input() {
  if (held_) real_.discard_input();
}
bool KeptByteStream::open_real(std::string& why) {
  if (real_.open() == hal::StreamError::Ok) return true;
  why = real_.detail().empty() ? std::string("open failed") : std::string(real_.detail());
  return false;
}

hal::LinkStatus KeptFtdiLink::open() {
  if (!held_) held_ = handover_.take();
  // NotFound: the Falcon driver reports DeviceNotFound and the control task asks again later.
  return held_ ? hal::LinkStatus::Ok : hal::LinkStatus::NotFound;
}
void KeptFtdiLink::close() {
  if (!held_) return;
  held_ = false;
  handover_.give_back();
}
hal::FtdiIoResult KeptFtdiLink::read(std::span<std::uint8_t> out) {
  if (!held_) return {hal::LinkStatus::NotOpen, 0};
  return real_.read(out);
}
hal::FtdiIoResult KeptFtdiLink::write(std::span<const std::uint8_t> data) {
  if (!held_) return {hal::LinkStatus::NotOpen, 0};
  return real_.write(data);
}
bool KeptFtdiLink::open_real(std::string& why) {
  if (real_.open() == hal::LinkStatus::Ok) return true;
  why = real_.last_error();
  if (why.empty()) why = "open failed";
  return false;
}

hal::CanStatus KeptCanChannel::open() {
  if (!held_) held_ = handover_.take();
  return held_ ? hal::CanStatus::Ok : hal::CanStatus::NotOpen;
}
void KeptCanChannel::close() {
  if (!held_) return;
  held_ = false;
  handover_.give_back();
}
hal::CanStatus KeptCanChannel::receive(hal::CanFrame& out, hal::Nanoseconds timeout) {
  if (!held_) return hal::CanStatus::NotOpen;
  return real_.receive(out, timeout);
}
bool KeptCanChannel::open_real(std::string& why) {
  const hal::CanStatus s = real_.open();
  if (s == hal::CanStatus::Ok) return true;
  why = std::string(hal::to_string(s)) + ": " + real_.last_error();
  return false;
}

// --- the keeper ---

namespace {
hal::Nanoseconds steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

DeviceKeeper::DeviceKeeper(std::vector<KeptDevice*> devices, DeviceKeeperOptions options) : opt_(std::move(options)) {
  for (KeptDevice* d : devices) slots_.push_back(Slot{d, 0, {}});
}

DeviceKeeper::~DeviceKeeper() { stop(); }

void DeviceKeeper::say(Slot& s, const std::string& what) {
  if (what == s.last_report) return;  // each condition once, until it changes
  s.last_report = what;
  if (opt_.report) opt_.report(s.device->name() + ": " + what);
}

void DeviceKeeper::service(hal::Nanoseconds now) {
  for (Slot& s : slots_) {
    DeviceHandover& h = s.device->handover();
    if (h.owner() == DeviceHandover::Owner::Returned) {
      s.device->close_real();
      h.reclaim();
      say(s, "given back by the control task (lost or restarted): reopening");
      s.next_attempt = now;
    }
    if (h.owner() != DeviceHandover::Owner::Keeper || now < s.next_attempt) continue;
    attempts_.fetch_add(1, std::memory_order_relaxed);
    std::string why;
    if (s.device->open_real(why)) {
      h.offer();
      say(s, "opened, handed to the control task");
    } else {
      s.next_attempt = now + opt_.retry;
      say(s, "cannot open: " + why + " (retrying every " + std::to_string(opt_.retry / hal::kNsPerMs) + " ms)");
    }
  }
}

void DeviceKeeper::start() {
  if (thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = false;
  }
  thread_ = std::thread([this] {
    std::unique_lock<std::mutex> lk(mu_);
    while (!stop_) {
      lk.unlock();
      service(steady_ns());
      lk.lock();
      cv_.wait_for(lk, std::chrono::nanoseconds(opt_.poll), [this] { return stop_; });
    }
  });
}

void DeviceKeeper::stop() {
  if (thread_.joinable()) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  // The control task no longer runs: every transport is the keeper's again, whoever held it.
  for (Slot& s : slots_) {
    if (s.device->handover().owner() != DeviceHandover::Owner::Keeper) s.device->close_real();
    s.device->handover().reclaim();
  }
}

}  // namespace vf2::boards
