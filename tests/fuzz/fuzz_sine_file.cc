// libFuzzer target: a sine file (robot3d/actuation/sine_gait.h) for the caterpillar. Bad
// input is evorof::Error; anything else is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "robot3d/actuation/sine_gait.h"
#include "robot3d/common/error.h"
#include "robot3d/model/model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const robot3d::Model model =
      robot3d::LoadModel(EVOROF_SOURCE_DIR "/morphologies/caterpillar.urdf");
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    robot3d::SineGait gait = robot3d::SineGait::Travelling(model, 0.6, 0.5, 1.0);
    robot3d::ParseSineFile(text, "fuzz.csv", model, gait);
  } catch (const evorof::Error&) {
  }
  return 0;
}
