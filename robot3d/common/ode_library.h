#pragma once
// ODE's process-wide initialisation, done once per process.
//
// ODE 0.16 keeps process-global state (the QuickStep constraint-reordering
// random generator, the default threading implementation). Worlds are never
// stepped concurrently in one process: parallel evaluations are separate
// processes, and every evaluation seeds ODE's generator from its own seed.

#include <cstdint>
#include <string>

namespace robot3d {

/// Initialises ODE once for this process (thread-safe, idempotent).
void EnsureOdeInitialised();

/// Seeds ODE's process-global generator (dRandSetSeed) for one evaluation.
void SeedOde(std::uint64_t seed);

/// ODE's configuration string, e.g. "ODE double_precision ...".
std::string OdeConfiguration();

}  // namespace robot3d
