#pragma once
// ODE's process-wide state, in one place: its initialisation, its QuickStep random generator
// and its message handlers, and the lock every ODE world holds while it calls ODE.
//
// ODE 0.16 keeps process-global state (the QuickStep constraint-reordering random generator,
// the message handlers, per-thread collision data). An OdeEngine holds OdeLock while it
// builds, steps or casts rays, restores its own generator state before a step and saves it
// after (OdeRandomState / SeedOde), so worlds may be stepped interleaved or from several
// threads with the results each gives alone. ODE's generator is set in one place: SeedOde
// (docs/development.md, "Randomness").

#include <cstdint>
#include <mutex>
#include <string>

namespace robot3d {

/// Initialises ODE once for this process (thread-safe, idempotent).
void EnsureOdeInitialised();

/// Held while a world calls ODE: ODE initialised for the calling thread (its collision data
/// allocated once per thread), and no other world calling ODE meanwhile.
class OdeLock {
 public:
  OdeLock();
  ~OdeLock();
  OdeLock(const OdeLock&) = delete;
  OdeLock& operator=(const OdeLock&) = delete;

 private:
  std::unique_lock<std::recursive_mutex> lock_;
};

/// Sets ODE's process-global generator (dRandSetSeed): the only place that does. An engine
/// seeds it from SimOptions::seed when it builds its world, and sets it back to its own state
/// (OdeRandomState after its last step) before each step.
void SeedOde(std::uint64_t seed);

/// The state of ODE's generator now (dRandGetSeed).
std::uint64_t OdeRandomState();

/// The messages ODE reported through its message handler since the last call ("ODE 3: LCP
/// internal error, ..."; empty when none), and forgets them. ODE's error and debug
/// handlers never return: they throw robot3d::Error `internal error: ODE N: ...` with exit
/// code 1 (kExitInternal), since ODE would abort after them; the world whose call threw is
/// never called again (OdeEngine). Compile's sanity ranges keep user input from reaching them.
std::string TakeOdeMessages();

/// ODE's configuration string, e.g. "ODE double_precision ...".
std::string OdeConfiguration();

}  // namespace robot3d
