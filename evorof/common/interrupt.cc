#include "evorof/common/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace evorof {
namespace {

std::atomic<int> received{0};
static_assert(std::atomic<int>::is_always_lock_free, "read and written in a signal handler");

void OnSignal(int signal) {
  received.store(signal);
  // the next one takes the default action: a second Ctrl-C ends the process
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = SIG_DFL;
  sigaction(signal, &action, nullptr);
  static const char kMessage[] =
      "evorof: interrupted: stopping at the end of this generation (again to stop at once)\n";
  const ssize_t ignored = write(STDERR_FILENO, kMessage, sizeof(kMessage) - 1);
  (void)ignored;
}

}  // namespace

void CatchInterrupts() {
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // reads and writes of the run go on
  for (const int signal : {SIGINT, SIGTERM}) {
    // a signal ignored from the start stays ignored (a shell's background job ignores SIGINT)
    struct sigaction before;
    if (sigaction(signal, nullptr, &before) == 0 && before.sa_handler == SIG_IGN) continue;
    sigaction(signal, &action, nullptr);
  }
}

bool Interrupted() { return received.load() != 0; }

int InterruptSignal() { return received.load(); }

int InterruptedExitCode() { return 128 + (received.load() != 0 ? received.load() : SIGINT); }

}  // namespace evorof
