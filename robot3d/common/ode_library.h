#pragma once
// ODE's process-wide initialisation, done once per process.
//
// ODE 0.16 keeps process-global state (the QuickStep constraint-reordering
// random generator, the default threading implementation). Worlds are never
// stepped concurrently in one process: parallel evaluations are separate
// processes. ODE's generator is seeded in one place: State calls SeedOde with
// SimOptions::seed whenever it builds its world (constructor and Reset);
// nothing else seeds it (docs/development.md, "Randomness").

#include <cstdint>
#include <string>

namespace robot3d {

/// Initialises ODE once for this process (thread-safe, idempotent).
void EnsureOdeInitialised();

/// Seeds ODE's process-global generator (dRandSetSeed): the only place that does. Called by
/// State when it builds its world; a run's determinism depends on nobody else calling it.
void SeedOde(std::uint64_t seed);

/// The messages ODE reported through its message handler since the last call ("ODE 3: LCP
/// internal error, ..."; empty when none), and forgets them. ODE's error and debug
/// handlers never return: they print `robot3d: internal error: ...` and end the process
/// with exit code 1, since ODE would abort after them and an exception would unwind through
/// its frames; Compile's sanity ranges keep user input from reaching them.
std::string TakeOdeMessages();

/// ODE's configuration string, e.g. "ODE double_precision ...".
std::string OdeConfiguration();

}  // namespace robot3d
