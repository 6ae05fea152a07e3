// libFuzzer target: the lines of the external protocol as the engine reads them
// (ParseEnvLine, ParseEpisodeLine; evorof/wrapper/external_wrapper.h). The first byte
// chooses the number of observation values (0 to 15); the rest is the line, which goes
// through both parsers. They report bad lines as a message, so any crash or sanitizer
// report is a finding.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "evorof/wrapper/external_wrapper.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::vector<double> inputs(data[0] % 16);
  const std::string line(reinterpret_cast<const char*>(data) + 1, size - 1);
  evorof::ControllerShape shape;
  evorof::ParseEnvLine(line, shape);
  bool done = false;
  double fitness = 0.0;
  evorof::ParseEpisodeLine(line, inputs, done, fitness);
  return 0;
}
