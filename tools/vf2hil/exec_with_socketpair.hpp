#pragma once
// The mocks that run beside a command in another process (mock-safety-node, mock-falcon): a
// SOCK_SEQPACKET socketpair, the command started with its end as descriptor `child_fd` (every other
// end of it closed in the child), the mock's end returned. Mocks nest: `vf2hil mock-safety-node --fd 4
// vf2hil mock-falcon --fd 5 vf2d …` gives vf2d both descriptors.
#include <sys/types.h>

#include <string>
#include <vector>

namespace vf2hil {

struct Spawned {
  pid_t pid = -1;
  int mock_fd = -1;  // the mock's end (close-on-exec), -1 on failure
};
// Prints the reason (prefixed with `who`) and returns pid -1 on failure.
Spawned exec_with_socketpair(const std::vector<std::string>& command, int child_fd, const char* who);
// The command's exit code from a waitpid status (1 when it did not exit normally).
int exit_code_of(int wait_status);

}  // namespace vf2hil
