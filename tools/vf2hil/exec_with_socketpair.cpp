#include "exec_with_socketpair.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

namespace vf2hil {

Spawned exec_with_socketpair(const std::vector<std::string>& command, int child_fd, const char* who) {
  Spawned s;
  if (command.empty()) {
    std::fprintf(stderr, "%s: needs a command to run\n", who);
    return s;
  }
  if (child_fd < 3) {
    std::fprintf(stderr, "%s: --fd %d: the command's descriptor must be 3 or more (0..2 are its stdio)\n", who, child_fd);
    return s;
  }
  int fds[2] = {-1, -1};
  // Close-on-exec on both: the command gets only the dup2'ed copy (dup2 clears the flag), so when it
  // exits nothing else holds its end and the mock sees the hang-up.
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) {
    std::fprintf(stderr, "%s: socketpair: ", who);
    std::perror("");
    return s;
  }
  const pid_t child = ::fork();
  if (child < 0) {
    std::fprintf(stderr, "%s: fork: ", who);
    std::perror("");
    ::close(fds[0]);
    ::close(fds[1]);
    return s;
  }
  if (child == 0) {
    if (fds[1] == child_fd) {
      (void)::fcntl(child_fd, F_SETFD, 0);
    } else if (::dup2(fds[1], child_fd) < 0) {
      std::perror("dup2");
      ::_exit(127);
    }
    std::vector<char*> argv;
    for (const auto& a : command) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execvp(argv[0], argv.data());
    std::fprintf(stderr, "%s: exec %s: ", who, argv[0]);
    std::perror("");
    ::_exit(127);
  }
  ::close(fds[1]);
  s.pid = child;
  s.mock_fd = fds[0];
  return s;
}

int exit_code_of(int wait_status) { return WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 1; }

}  // namespace vf2hil
