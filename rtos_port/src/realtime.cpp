#include "vf2/rtos/realtime.hpp"

#include <alloca.h>
#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>
#include <condition_variable>
#include <stdexcept>

namespace vf2::rtos {
namespace {

std::string limit_text(int resource, bool bytes) {
  rlimit lim{};
  if (getrlimit(resource, &lim) != 0) return "unknown";
  if (lim.rlim_cur == RLIM_INFINITY) return "unlimited";
  if (bytes) return std::to_string(lim.rlim_cur / 1024) + " KiB";
  return std::to_string(lim.rlim_cur);
}

// Effective capability bit from /proc/self/status (no libcap dependency).
int has_capability(int bit) {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("CapEff:", 0) == 0) {
      const std::uint64_t mask = std::stoull(line.substr(7), nullptr, 16);
      return ((mask >> bit) & 1U) != 0 ? 1 : 0;
    }
  }
  return -1;
}

std::string yes_no(int v) { return v < 0 ? "unknown" : (v != 0 ? "yes" : "no"); }

std::string errno_name(int e) {
  switch (e) {
    case EPERM: return "EPERM";
    case EINVAL: return "EINVAL";
    case ENOMEM: return "ENOMEM";
    case EAGAIN: return "EAGAIN";
    default: return "errno " + std::to_string(e);
  }
}

std::mutex g_warning_mutex;
bool g_warned = false;
WarningSink g_sink;

}  // namespace

const RtSystem& posix_rt_system() {
  static const RtSystem system{
      [](int priority) {
        sched_param param{};
        param.sched_priority = priority;
        return pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
      },
      [](int cpu) {
        if (cpu < 0 || cpu >= CPU_SETSIZE) return EINVAL;
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(static_cast<std::size_t>(cpu), &set);
        return pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
      },
      [] { return mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? 0 : errno; },
      [] {
        // Capability numbers from <linux/capability.h>: CAP_IPC_LOCK 14, CAP_SYS_NICE 23.
        return "RLIMIT_RTPRIO=" + limit_text(RLIMIT_RTPRIO, false) +
               ", RLIMIT_MEMLOCK=" + limit_text(RLIMIT_MEMLOCK, true) + ", CAP_SYS_NICE=" + yes_no(has_capability(23)) +
               ", CAP_IPC_LOCK=" + yes_no(has_capability(14)) + ", euid=" + std::to_string(geteuid());
      }};
  return system;
}

bool RtReport::degraded() const noexcept {
  return (priority_requested > 0 && !fifo_granted) || (cpu_requested >= 0 && !affinity_granted) ||
         (memory_lock_requested && !memory_locked);
}

std::string RtReport::warning() const {
  if (!degraded()) return {};
  std::string missing;
  auto add = [&missing](const std::string& item) { missing += (missing.empty() ? "" : "; ") + item; };
  if (priority_requested > 0 && !fifo_granted)
    add("SCHED_FIFO priority " + std::to_string(priority_requested) + " refused (" + errno_name(fifo_errno) +
        "), the loop runs SCHED_OTHER");
  if (memory_lock_requested && !memory_locked)
    add("mlockall(MCL_CURRENT|MCL_FUTURE) refused (" + errno_name(memory_lock_errno) +
        "), pages may fault or swap in the loop");
  if (cpu_requested >= 0 && !affinity_granted)
    add("CPU affinity to cpu " + std::to_string(cpu_requested) + " refused (" + errno_name(affinity_errno) +
        ": the CPU does not exist or is outside this process's cpuset)");
  const int prio = priority_requested > 0 ? priority_requested : 80;
  return "vf2: WARNING: running without full real-time guarantees: " + missing + ". Limits now: " +
         (limits.empty() ? std::string("unknown") : limits) +
         ". To grant: in the systemd unit set LimitRTPRIO=" + std::to_string(prio) +
         " and LimitMEMLOCK=infinity (or AmbientCapabilities=CAP_SYS_NICE CAP_IPC_LOCK); for a login user add "
         "/etc/security/limits.d/90-vf2.conf with '<user> - rtprio " + std::to_string(prio) +
         "' and '<user> - memlock unlimited' and log in again; in a container run with --cap-add=SYS_NICE "
         "--cap-add=IPC_LOCK --ulimit rtprio=" + std::to_string(prio) +
         " --ulimit memlock=-1 (with cgroup-v1 RT group scheduling also give the cgroup cpu.rt_runtime_us). "
         "The loop keeps running, with larger wake-up latency.";
}

std::string RtReport::describe() const {
  std::string s = fifo_granted ? "SCHED_FIFO " + std::to_string(priority_granted) : std::string("SCHED_OTHER");
  if (priority_requested > 0 && !fifo_granted) s += " (FIFO " + std::to_string(priority_requested) + " refused)";
  if (cpu_requested >= 0)
    s += affinity_granted ? ", cpu " + std::to_string(cpu_requested) : ", cpu " + std::to_string(cpu_requested) + " refused";
  if (memory_lock_requested) s += memory_locked ? ", memory locked" : ", memory NOT locked";
  if (stack_prefaulted_bytes > 0) s += ", stack " + std::to_string(stack_prefaulted_bytes / 1024) + " KiB prefaulted";
  return s;
}

void set_rt_warning_sink(WarningSink sink) {
  const std::lock_guard<std::mutex> lock(g_warning_mutex);
  g_sink = std::move(sink);
}

bool warn_once_if_degraded(const RtReport& report) {
  if (!report.degraded()) return false;
  const std::lock_guard<std::mutex> lock(g_warning_mutex);
  if (g_warned) return false;
  g_warned = true;
  const std::string text = report.warning();
  if (g_sink)
    g_sink(text);
  else
    std::fprintf(stderr, "%s\n", text.c_str());
  return true;
}

void reset_rt_warning_for_tests() {
  const std::lock_guard<std::mutex> lock(g_warning_mutex);
  g_warned = false;
}

RtReport apply_realtime(const RtThreadConfig& config, const RtSystem& system) {
  RtReport report;
  report.priority_requested = config.priority;
  report.cpu_requested = config.cpu;
  report.memory_lock_requested = config.lock_memory;
  if (config.lock_memory) {
    // mlockall is idempotent; repeating it per thread is cheap and keeps the report truthful.
    report.memory_lock_errno = system.lock_all_memory();
    report.memory_locked = report.memory_lock_errno == 0;
  }
  if (config.cpu >= 0) {
    report.affinity_errno = system.set_affinity(config.cpu);
    report.affinity_granted = report.affinity_errno == 0;
  }
  if (config.priority > 0) {
    const int max_priority = sched_get_priority_max(SCHED_FIFO);
    if (config.priority > max_priority) {
      report.fifo_errno = EINVAL;
    } else {
      report.fifo_errno = system.set_fifo_priority(config.priority);
    }
    report.fifo_granted = report.fifo_errno == 0;
    report.priority_granted = report.fifo_granted ? config.priority : 0;
  }
  if (report.degraded() && system.describe_limits) report.limits = system.describe_limits();
  return report;
}

// ---------------------------------------------------------------------------------------------------
namespace {
// Stack headroom kept beyond the prefaulted part: the body's own frames, libc's and the sanitizers'.
constexpr std::size_t kStackHeadroom = 64 * 1024;

// Bytes of this thread's stack below the current frame (glibc also carves static TLS out of the
// requested stack size — large under the sanitizers — so the real figure is measured, not assumed).
std::size_t stack_available_below_here() {
  pthread_attr_t attr;
  if (pthread_getattr_np(pthread_self(), &attr) != 0) return 0;
  void* low = nullptr;
  std::size_t size = 0;
  const int rc = pthread_attr_getstack(&attr, &low, &size);
  pthread_attr_destroy(&attr);
  if (rc != 0) return 0;
  const unsigned char marker = 0;
  const auto here = reinterpret_cast<std::uintptr_t>(&marker);
  const auto bottom = reinterpret_cast<std::uintptr_t>(low);
  return here > bottom ? static_cast<std::size_t>(here - bottom) : 0;
}

// Touches `bytes` of this thread's stack, page by page, below the caller's frame (alloca: freed on
// return), so the loop never takes a first-touch page fault on its stack; with mlockall
// (MCL_FUTURE) the pages then stay resident. noinline: the frame must really be this deep.
[[gnu::noinline]] std::size_t prefault_stack(std::size_t wanted) {
  const std::size_t available = stack_available_below_here();
  const std::size_t bytes =
      std::min(wanted, available > 2 * kStackHeadroom ? available - 2 * kStackHeadroom : std::size_t{0});
  if (bytes == 0) return 0;
  auto* area = static_cast<volatile unsigned char*>(alloca(bytes));
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  for (std::size_t i = 0; i < bytes; i += page) area[i] = 0;
  area[bytes - 1] = 0;
  return bytes;
}
}  // namespace

struct RtThread::State {
  RtThreadConfig config;
  std::function<void()> body;
  const RtSystem* system = nullptr;
  RtReport report;
  pthread_t thread{};
  bool started = false;
  bool joined = false;
  std::mutex mutex;
  std::condition_variable ready_cv;
  bool ready = false;

  static void* trampoline(void* arg) {
    auto* self = static_cast<State*>(arg);
    // Memory lock first (MCL_FUTURE covers the stack pages touched next), then the stack.
    RtReport r = apply_realtime(self->config, *self->system);
    r.stack_prefaulted_bytes = prefault_stack(self->config.stack_bytes);
    if (!self->config.name.empty()) pthread_setname_np(pthread_self(), self->config.name.substr(0, 15).c_str());
    {
      const std::lock_guard<std::mutex> lock(self->mutex);
      self->report = r;
      self->ready = true;
    }
    self->ready_cv.notify_all();
    self->body();
    return nullptr;
  }
};

RtThread::RtThread(const RtThreadConfig& config, std::function<void()> body, const RtSystem& system)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.config = config;
  s.body = std::move(body);
  s.system = &system;
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  // Room for the prefaulted part, the headroom on both sides, and glibc's static TLS (about 0.5 MiB
  // under ThreadSanitizer). Only virtual size until touched, though mlockall(MCL_FUTURE) makes the
  // whole stack resident — 1.5 MiB per real-time thread is the price of never faulting.
  const std::size_t wanted = std::max<std::size_t>(config.stack_bytes + 4 * kStackHeadroom + 1024 * 1024,
                                                   static_cast<std::size_t>(PTHREAD_STACK_MIN));
  const std::size_t stack_size = (wanted + page - 1) / page * page;
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  int rc = pthread_attr_setstacksize(&attr, stack_size);
  if (rc == 0) rc = pthread_create(&s.thread, &attr, &State::trampoline, &s);
  pthread_attr_destroy(&attr);
  if (rc != 0)
    throw std::runtime_error("vf2::rtos::RtThread '" + config.name + "': cannot start a thread with a " +
                             std::to_string(stack_size / 1024) + " KiB stack: " + std::strerror(rc));
  s.started = true;
  std::unique_lock<std::mutex> lock(s.mutex);
  s.ready_cv.wait(lock, [&s] { return s.ready; });
}

RtThread::~RtThread() { join(); }

const RtReport& RtThread::report() const noexcept { return state_->report; }

bool RtThread::joinable() const noexcept { return state_->started && !state_->joined; }

void RtThread::join() {
  if (!joinable()) return;
  pthread_join(state_->thread, nullptr);
  state_->joined = true;
}

// ---------------------------------------------------------------------------------------------------
CpuDmaLatencyGuard::CpuDmaLatencyGuard() {
  fd_ = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (fd_ < 0) return;
  const std::int32_t zero = 0;
  if (write(fd_, &zero, sizeof(zero)) != static_cast<ssize_t>(sizeof(zero))) {
    close(fd_);
    fd_ = -1;
  }
}

CpuDmaLatencyGuard::~CpuDmaLatencyGuard() {
  if (fd_ >= 0) close(fd_);  // closing the file ends the request
}

}  // namespace vf2::rtos
