// Real-time threads: the report tells what was granted; refusals give one warning that names what is
// missing and how to grant it.
#include <catch2/catch.hpp>

#include <grp.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <vector>

#include "vf2/rtos/realtime.hpp"

using namespace vf2::rtos;

namespace {
// A system that refuses everything, the way an unprivileged container does.
RtSystem refusing_system() {
  RtSystem s = posix_rt_system();
  s.set_fifo_priority = [](int) { return EPERM; };
  s.set_affinity = [](int) { return EINVAL; };
  s.lock_all_memory = [] { return ENOMEM; };
  s.describe_limits = [] { return std::string("RLIMIT_RTPRIO=0, RLIMIT_MEMLOCK=64 KiB, CAP_SYS_NICE=no"); };
  return s;
}
RtSystem granting_system(std::vector<std::string>& calls) {
  RtSystem s = posix_rt_system();
  s.set_fifo_priority = [&calls](int p) { calls.push_back("fifo " + std::to_string(p)); return 0; };
  s.set_affinity = [&calls](int c) { calls.push_back("cpu " + std::to_string(c)); return 0; };
  s.lock_all_memory = [&calls] { calls.push_back("mlockall"); return 0; };
  return s;
}
}  // namespace

TEST_CASE("apply_realtime reports everything granted when the system grants it", "[rtos][realtime]") {
  std::vector<std::string> calls;
  const RtSystem system = granting_system(calls);
  RtThreadConfig config;
  config.priority = 70;
  config.cpu = 1;
  const RtReport r = apply_realtime(config, system);
  CHECK(calls == std::vector<std::string>{"mlockall", "cpu 1", "fifo 70"});
  CHECK(r.fifo_granted);
  CHECK(r.priority_granted == 70);
  CHECK(r.affinity_granted);
  CHECK(r.memory_locked);
  CHECK_FALSE(r.degraded());
  CHECK(r.warning().empty());
  CHECK(r.describe() == "SCHED_FIFO 70, cpu 1, memory locked");
}

TEST_CASE("apply_realtime on a refusing system: degraded, with one warning saying what and how",
          "[rtos][realtime]") {
  const RtSystem system = refusing_system();
  RtThreadConfig config;
  config.priority = 80;
  config.cpu = 3;
  const RtReport r = apply_realtime(config, system);
  CHECK_FALSE(r.fifo_granted);
  CHECK(r.priority_granted == 0);
  CHECK(r.fifo_errno == EPERM);
  CHECK_FALSE(r.affinity_granted);
  CHECK(r.affinity_errno == EINVAL);
  CHECK_FALSE(r.memory_locked);
  CHECK(r.memory_lock_errno == ENOMEM);
  CHECK(r.degraded());
  const std::string w = r.warning();
  CHECK_THAT(w, Catch::Contains("SCHED_FIFO priority 80 refused (EPERM)"));
  CHECK_THAT(w, Catch::Contains("mlockall(MCL_CURRENT|MCL_FUTURE) refused (ENOMEM)"));
  CHECK_THAT(w, Catch::Contains("CPU affinity to cpu 3 refused"));
  CHECK_THAT(w, Catch::Contains("Limits now: RLIMIT_RTPRIO=0, RLIMIT_MEMLOCK=64 KiB, CAP_SYS_NICE=no."));
  CHECK_THAT(w, Catch::Contains("LimitRTPRIO=80"));
  CHECK_THAT(w, Catch::Contains("LimitMEMLOCK=infinity"));
  CHECK_THAT(w, Catch::Contains("/etc/security/limits.d/"));
  CHECK_THAT(w, Catch::Contains("--cap-add=SYS_NICE"));
  CHECK(r.describe() == "SCHED_OTHER (FIFO 80 refused), cpu 3 refused, memory NOT locked");

  // One warning per process, however many threads are refused.
  std::vector<std::string> printed;
  set_rt_warning_sink([&printed](const std::string& text) { printed.push_back(text); });
  reset_rt_warning_for_tests();
  CHECK(warn_once_if_degraded(r));
  CHECK_FALSE(warn_once_if_degraded(r));
  CHECK_FALSE(warn_once_if_degraded(apply_realtime(config, system)));
  REQUIRE(printed.size() == 1);
  CHECK(printed[0] == w);
  set_rt_warning_sink({});
}

TEST_CASE("apply_realtime: nothing requested is nothing missing, an out-of-range priority is EINVAL",
          "[rtos][realtime]") {
  const RtSystem system = refusing_system();
  RtThreadConfig none;
  none.priority = 0;
  none.cpu = -1;
  none.lock_memory = false;
  const RtReport r = apply_realtime(none, system);
  CHECK_FALSE(r.degraded());
  CHECK(r.describe() == "SCHED_OTHER");
  std::vector<std::string> calls;
  RtThreadConfig too_high;
  too_high.priority = 150;
  too_high.lock_memory = false;
  const RtReport h = apply_realtime(too_high, granting_system(calls));
  CHECK_FALSE(h.fifo_granted);
  CHECK(h.fifo_errno == EINVAL);
  CHECK(calls.empty());
  // The real limits text names the rlimits and capabilities.
  const std::string limits = posix_rt_system().describe_limits();
  CHECK_THAT(limits, Catch::Contains("RLIMIT_RTPRIO=") && Catch::Contains("RLIMIT_MEMLOCK=") &&
                         Catch::Contains("CAP_SYS_NICE=") && Catch::Contains("CAP_IPC_LOCK="));
}

TEST_CASE("RtThread: prefaulted stack, name, and a report that matches the thread's real policy",
          "[rtos][realtime]") {
  RtThreadConfig config;
  config.priority = 10;
  config.lock_memory = false;  // see the executor smoke test: not under the sanitizers' shadow maps
  config.stack_bytes = 256 * 1024;
  config.name = "vf2-test-rt-thread-long-name";
  int policy = -1;
  int priority = -1;
  char name[32] = {};
  RtThread thread(config, [&] {
    sched_param param{};
    pthread_getschedparam(pthread_self(), &policy, &param);
    priority = param.sched_priority;
    pthread_getname_np(pthread_self(), name, sizeof name);
  });
  thread.join();
  const RtReport& r = thread.report();
  CHECK(r.stack_prefaulted_bytes >= 256 * 1024);
  CHECK(std::string(name) == "vf2-test-rt-thr");  // 15 characters
  if (r.fifo_granted) {
    CHECK(policy == SCHED_FIFO);
    CHECK(priority == 10);
  } else {
    CHECK(policy == SCHED_OTHER);
    WARN("SCHED_FIFO not granted on this machine: " << r.warning());
  }
}

TEST_CASE("apply_realtime as an unprivileged user is refused for real (EPERM), not faked",
          "[rtos][realtime]") {
  if (geteuid() != 0) {
    WARN("not root: cannot drop to an unprivileged user to exercise the real refusal path");
    return;
  }
  int fds[2];
  REQUIRE(pipe(fds) == 0);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // Become `nobody` with no RT rlimit: no CAP_SYS_NICE, RLIMIT_RTPRIO 0.
    rlimit zero{0, 0};
    setrlimit(RLIMIT_RTPRIO, &zero);
    int ok = setgroups(0, nullptr) == 0 && setgid(65534) == 0 && setuid(65534) == 0;
    RtThreadConfig config;
    config.priority = 80;
    config.lock_memory = false;
    const RtReport r = apply_realtime(config);
    const int result[3] = {ok, r.fifo_granted ? 1 : 0, r.fifo_errno};
    (void)!write(fds[1], result, sizeof result);
    _exit(0);
  }
  close(fds[1]);
  int result[3] = {-1, -1, -1};
  const auto n = read(fds[0], result, sizeof result);
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(n == static_cast<ssize_t>(sizeof result));
  REQUIRE(result[0] == 1);  // the child did drop its privileges
  CHECK(result[1] == 0);
  CHECK(result[2] == EPERM);
}
