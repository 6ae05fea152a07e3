// libFuzzer target: an arena file (robot3d/world/arena.h). Bad input is evorof::Error;
// anything else is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "robot3d/common/error.h"
#include "robot3d/world/arena.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    robot3d::ParseArena(text, "fuzz.arena");
  } catch (const evorof::Error&) {
  }
  return 0;
}
