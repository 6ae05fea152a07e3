#pragma once
// Ctrl-C (SIGINT), SIGTERM and SIGHUP (the terminal closed) during a run: the first asks the run to
// stop at the end of its current generation (checkpoint and summary written, `evorof run --resume`
// continues it); a second ends the process at once, as the signal would have, and with it the
// process groups of its children (external environments).

#include <string>

namespace evorof {

/// Catches SIGINT, SIGTERM and SIGHUP from now on, unless the process started with one
/// ignored (a shell's background job ignores SIGINT, nohup SIGHUP); the first signal writes
/// `message` (a line) to stderr. Call it before forking workers: they inherit it and finish their
/// episodes instead of dying under the parent. Idempotent.
void CatchInterrupts(
    const char* message =
        "evorof: interrupted: stopping at the end of this generation (again to stop at once)\n");

/// In a forked worker: a signal is caught as in its parent but writes nothing (the parent
/// speaks for the run).
void SilenceInterruptMessage();

/// A child's process group (its pid) to end with SIGKILL when a second signal ends this
/// process; up to 256 at a time (more are not tracked). RemoveChildProcessGroup when the
/// child is gone.
void AddChildProcessGroup(int pgid);
void RemoveChildProcessGroup(int pgid);

/// True once SIGINT, SIGTERM or SIGHUP arrived after CatchInterrupts().
bool Interrupted();

/// The signal that arrived (SIGINT, SIGTERM or SIGHUP), 0 if none.
int InterruptSignal();

/// Exit status of a run stopped by a signal: 128 + the signal, as shells report it.
int InterruptedExitCode();

/// How a child process ended, from its waitpid status: "exit status 3", "killed by signal 9
/// (Killed)".
std::string DescribeWaitStatus(int status);

}  // namespace evorof
