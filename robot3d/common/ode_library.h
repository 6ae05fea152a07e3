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

/// ODE's configuration string, e.g. "ODE double_precision ...".
std::string OdeConfiguration();

}  // namespace robot3d
