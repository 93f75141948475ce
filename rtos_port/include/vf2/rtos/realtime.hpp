#pragma once
// Real-time threads: SCHED_FIFO priority, CPU affinity, a prefaulted stack and
// mlockall(MCL_CURRENT | MCL_FUTURE).
//
// Degraded mode: where the process may not have these (no root, RLIMIT_RTPRIO = 0, a container without
// CAP_SYS_NICE / CAP_IPC_LOCK) the thread runs anyway, and the process prints ONE warning (the first
// time anything is refused) naming what is missing and how to grant it. Every call returns an
// RtReport saying exactly what was granted, so the daemon and the tests can inspect it.
#include <cstddef>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>

namespace vf2::rtos {

struct RtThreadConfig {
  // SCHED_FIFO priority 1..99; 0 = stay SCHED_OTHER (no real-time request). Linux convention: keep
  // 99 for the kernel's own watchdog threads; the control loop uses 80 (cyclictest's usual choice).
  int priority = 80;
  int cpu = -1;                          // pin to this CPU; -1 = no affinity request
  std::size_t stack_bytes = 512 * 1024;  // touched page by page when the thread starts (stack is larger)
  bool lock_memory = true;               // mlockall(MCL_CURRENT | MCL_FUTURE): process-wide
  std::string name = "vf2-rt";           // pthread name (truncated to 15 characters)
};

// What was asked for and what the kernel granted. errno values are 0 when granted or not requested.
struct RtReport {
  int priority_requested = 0;
  bool fifo_granted = false;
  int priority_granted = 0;  // 0 when running SCHED_OTHER
  int fifo_errno = 0;

  int cpu_requested = -1;
  bool affinity_granted = false;
  int affinity_errno = 0;

  bool memory_lock_requested = false;
  bool memory_locked = false;
  int memory_lock_errno = 0;

  std::size_t stack_prefaulted_bytes = 0;

  // The limits in force when something was refused (RtSystem::describe_limits), for the warning.
  std::string limits;

  // True when anything requested was refused.
  [[nodiscard]] bool degraded() const noexcept;
  // One paragraph: what is missing (with the limits that caused it) and how to grant it; empty when
  // nothing is missing.
  [[nodiscard]] std::string warning() const;
  // "SCHED_FIFO 80, cpu 1, memory locked, stack 512 KiB prefaulted" — for status lines and reports.
  [[nodiscard]] std::string describe() const;
};

// The system calls behind apply_realtime, replaceable so the refusal paths can be tested on a machine
// that grants everything. Each returns 0 or an errno value.
struct RtSystem {
  std::function<int(int priority)> set_fifo_priority;  // the calling thread
  std::function<int(int cpu)> set_affinity;            // the calling thread
  std::function<int()> lock_all_memory;                // mlockall(MCL_CURRENT | MCL_FUTURE)
  // A short description of the limits that matter (RLIMIT_RTPRIO, RLIMIT_MEMLOCK, capabilities).
  std::function<std::string()> describe_limits;
};
[[nodiscard]] const RtSystem& posix_rt_system();

// Where the single degraded-mode warning goes (default: stderr). Tests capture it here.
using WarningSink = std::function<void(const std::string&)>;
void set_rt_warning_sink(WarningSink sink);
// Prints report.warning() through the sink if the report is degraded and no warning was printed
// before in this process. Returns true if it printed.
bool warn_once_if_degraded(const RtReport& report);
// Re-arms the once-per-process warning (tests only).
void reset_rt_warning_for_tests();

// Applies the configuration to the CALLING thread (priority, affinity) and to the process (memory
// lock, idempotent). Never fails: what is refused is reported. The stack
// is not touched here (see RtThread). Does not print; call warn_once_if_degraded.
[[nodiscard]] RtReport apply_realtime(const RtThreadConfig& config, const RtSystem& system = posix_rt_system());

// A thread started with a real-time configuration: inside the new thread, before `body` runs, the
// settings are applied and `stack_bytes` of its stack are prefaulted; the constructor returns only
// once that is done (so report() is final). Joins on destruction.
class RtThread {
 public:
  RtThread(const RtThreadConfig& config, std::function<void()> body, const RtSystem& system = posix_rt_system());
  ~RtThread();
  RtThread(const RtThread&) = delete;
  RtThread& operator=(const RtThread&) = delete;

  [[nodiscard]] const RtReport& report() const noexcept;
  void join();
  [[nodiscard]] bool joinable() const noexcept;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Holds /dev/cpu_dma_latency at 0 µs while alive (as cyclictest does), so the CPU does not enter deep
// idle states between ticks. Harmless where the file is missing or not writable (active() == false).
class CpuDmaLatencyGuard {
 public:
  CpuDmaLatencyGuard();
  ~CpuDmaLatencyGuard();
  CpuDmaLatencyGuard(const CpuDmaLatencyGuard&) = delete;
  CpuDmaLatencyGuard& operator=(const CpuDmaLatencyGuard&) = delete;
  [[nodiscard]] bool active() const noexcept { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace vf2::rtos
