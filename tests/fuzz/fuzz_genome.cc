// libFuzzer target: genome text (evorof/genome/text_format.h), and the same text restored by
// the controller factory (every type by its header: ann, snn, cpg, sine). Bad input is
// evorof::Error; anything else is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "evorof/common/error.h"
#include "evorof/control/evolvable.h"
#include "evorof/genome/text_format.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    evorof::ParseGenomeText(text, "fuzz.genome");
  } catch (const evorof::Error&) {
  }
  try {
    evorof::ControllerFactory::Instance().Load(text, "fuzz.genome");
  } catch (const evorof::Error&) {
  }
  return 0;
}
