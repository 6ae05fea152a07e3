#include "evorof/common/interrupt.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace evorof {
namespace {

std::atomic<int> received{0};
std::atomic<const char*> first_message{nullptr};
constexpr int kGroups = 256;
std::atomic<int> groups[kGroups];
static_assert(std::atomic<int>::is_always_lock_free, "read and written in a signal handler");
static_assert(std::atomic<const char*>::is_always_lock_free, "read in a signal handler");

void OnSignal(int signal) {
  if (received.load() != 0) {
    // the second: the children's groups end, then this process as the signal would end it
    for (std::atomic<int>& g : groups) {
      const int pgid = g.load();
      if (pgid > 0) kill(-pgid, SIGKILL);
    }
    struct sigaction action;
    std::memset(&action, 0, sizeof(action));
    action.sa_handler = SIG_DFL;
    sigaction(signal, &action, nullptr);
    raise(signal);  // delivered when this handler returns
    return;
  }
  received.store(signal);
  const char* message = first_message.load();
  if (message) {
    const ssize_t ignored = write(STDERR_FILENO, message, std::strlen(message));
    (void)ignored;
  }
}

}  // namespace

void CatchInterrupts(const char* message) {
  first_message.store(message);
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // reads and writes of the run go on
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    // a signal ignored from the start stays ignored (a shell's background job ignores SIGINT)
    struct sigaction before;
    if (sigaction(signal, nullptr, &before) == 0 && before.sa_handler == SIG_IGN) continue;
    sigaction(signal, &action, nullptr);
  }
}

void SilenceInterruptMessage() { first_message.store(nullptr); }

void AddChildProcessGroup(int pgid) {
  for (std::atomic<int>& g : groups) {
    int empty = 0;
    if (g.compare_exchange_strong(empty, pgid)) return;
  }
}

void RemoveChildProcessGroup(int pgid) {
  for (std::atomic<int>& g : groups) {
    int expected = pgid;
    if (g.compare_exchange_strong(expected, 0)) return;
  }
}

bool Interrupted() { return received.load() != 0; }

int InterruptSignal() { return received.load(); }

std::string DescribeWaitStatus(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  return "stopped";
}

int InterruptedExitCode() { return 128 + (received.load() != 0 ? received.load() : SIGINT); }

}  // namespace evorof
