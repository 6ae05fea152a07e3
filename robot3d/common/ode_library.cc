#include "robot3d/common/ode_library.h"

#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <string>

#include <ode/ode.h>

#include "robot3d/common/error.h"

namespace robot3d {
namespace {

// ODE reports errors through these handlers; a message there is an internal
// failure of the simulator, never user input, so it becomes an exception the
// executables report as an internal error instead of an abort.
void OdeMessage(int num, const char* msg, va_list ap) {
  char buffer[512];
  std::vsnprintf(buffer, sizeof(buffer), msg, ap);
  std::fprintf(stderr, "robot3d: ODE message %d: %s\n", num, buffer);
}

// ODE's error and debug handlers abort by default; ours throw, and the step
// that caught it marks the simulation as failed instead of ending the process
[[noreturn]] void OdeFailure(int num, const char* msg, va_list ap) {
  char buffer[512];
  std::vsnprintf(buffer, sizeof(buffer), msg, ap);
  throw std::runtime_error("ODE error " + std::to_string(num) + ": " + buffer);
}

}  // namespace

void EnsureOdeInitialised() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (dInitODE2(0) == 0) throw Error("ODE failed to initialise");
    dAllocateODEDataForThread(dAllocateMaskAll);
    dSetMessageHandler(&OdeMessage);
    dSetErrorHandler(&OdeFailure);
    dSetDebugHandler(&OdeFailure);
  });
}

void SeedOde(std::uint64_t seed) {
  EnsureOdeInitialised();
  dRandSetSeed(static_cast<unsigned long>(seed));
}

std::string OdeConfiguration() {
  EnsureOdeInitialised();
  return dGetConfiguration();
}

}  // namespace robot3d
