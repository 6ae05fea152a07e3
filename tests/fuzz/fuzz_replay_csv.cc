// libFuzzer target: the input CSV of `evorof replay` (ParseNumberCsv, evorof/app/commands.h).
// The first byte chooses the number of columns (1 to 16), the rest is the file. Bad input is
// evorof::Error; anything else is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "evorof/app/commands.h"
#include "evorof/common/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int columns = 1 + data[0] % 16;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    evorof::ParseNumberCsv(text, "fuzz.csv", columns);
  } catch (const evorof::Error&) {
  }
  return 0;
}
