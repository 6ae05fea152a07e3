// libFuzzer target: genome text (evorof/genome/text_format.h). Bad input is evorof::Error;
// anything else is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "evorof/common/error.h"
#include "evorof/genome/text_format.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    evorof::ParseGenomeText(text, "fuzz.genome");
  } catch (const evorof::Error&) {
  }
  return 0;
}
