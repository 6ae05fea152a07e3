#pragma once
// Ctrl-C (SIGINT) and SIGTERM during a run: the first asks the run to stop at the end of
// its current generation (checkpoint and summary written, `evorof run --resume` continues
// it); a second ends the process at once, as the signal would have.

namespace evorof {

/// Catches SIGINT and SIGTERM from now on, unless the process started with one ignored (a
/// shell's background job ignores SIGINT). Call it before forking workers: they inherit it
/// and finish their episodes instead of dying under the parent. Idempotent.
void CatchInterrupts();

/// True once SIGINT or SIGTERM arrived after CatchInterrupts().
bool Interrupted();

/// The signal that arrived (SIGINT or SIGTERM), 0 if none.
int InterruptSignal();

/// Exit status of a run stopped by a signal: 128 + the signal, as shells report it.
int InterruptedExitCode();

}  // namespace evorof
