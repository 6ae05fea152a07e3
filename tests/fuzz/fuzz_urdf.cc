// libFuzzer target: a URDF with robot3d's extensions, loaded and compiled (sanity ranges
// included) as `robot3d check` does. Bad input is evorof::Error; anything else is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "robot3d/common/error.h"
#include "robot3d/model/model.h"
#include "robot3d/model/urdf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  robot3d::LoadOptions options;
  options.warn = [](const std::string&) {};
  try {
    robot3d::Compile(robot3d::LoadUrdfString(text, "fuzz.urdf", options));
  } catch (const evorof::Error&) {
  }
  return 0;
}
