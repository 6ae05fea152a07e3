#include "robot3d/physics/ode/ode_library.h"

#include <cstdio>
#include <mutex>
#include <string>

#include <ode/ode.h>

#include "robot3d/common/error.h"

namespace robot3d {
namespace {

// what ODE's message handler recorded since the last TakeOdeMessages (ODE's handlers are
// process-wide, and worlds are stepped one at a time per process)
std::string& Recorded() {
  static std::string recorded;
  return recorded;
}

std::string Format(int num, const char* msg, va_list ap) {
  char buffer[512];
  std::vsnprintf(buffer, sizeof(buffer), msg, ap);
  return "ODE " + std::to_string(num) + ": " + buffer;
}

// a message (a solver or debug complaint) returns into ODE: it is recorded for the step
// loop to report
void OdeMessage(int num, const char* msg, va_list ap) {
  std::string& recorded = Recorded();
  if (recorded.size() < 2000) recorded += (recorded.empty() ? "" : "; ") + Format(num, msg, ap);
}

// ODE aborts (debug) or exits (error) when these return: they throw instead, an internal
// error (exit code 1 in the executables) that the caller sees as an exception, so that nothing
// ends the process (the Python module among the callers). The exception unwinds through ODE's
// frames and may leave the world it was in half-changed: the ODE engine then never calls ODE
// on that world again, not even to destroy it (OdeEngine, "broken"). Compile keeps every value
// in ranges ODE accepts, so reaching one is a bug.
[[noreturn]] void OdeFailure(int num, const char* msg, va_list ap) {
  const std::string failure = Format(num, msg, ap);
  std::string before;
  before.swap(Recorded());
  throw Error(SourceLocation{},
              "internal error: " + failure + (before.empty() ? "" : " after " + before),
              evorof::kExitInternal);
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

namespace {
std::recursive_mutex& OdeMutex() {
  static std::recursive_mutex mutex;
  return mutex;
}
}  // namespace

OdeLock::OdeLock() : lock_(OdeMutex()) {
  EnsureOdeInitialised();
  // ODE's collision data is per thread: allocated once for each thread that calls ODE
  thread_local bool allocated = false;
  if (!allocated) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    allocated = true;
  }
}

OdeLock::~OdeLock() = default;

void SeedOde(std::uint64_t seed) {
  EnsureOdeInitialised();
  dRandSetSeed(static_cast<unsigned long>(seed));
}

std::uint64_t OdeRandomState() {
  EnsureOdeInitialised();
  return dRandGetSeed();
}

std::string TakeOdeMessages() {
  std::string messages;
  messages.swap(Recorded());
  return messages;
}

std::string OdeConfiguration() {
  EnsureOdeInitialised();
  return dGetConfiguration();
}

}  // namespace robot3d
