#pragma once
// Test-only: the last non-empty line of a command's output, parsed as JSON
// (the summary line that `evorof run` and `replay-organism` print last).

#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace evorof::testing {

inline nlohmann::json LastJsonLine(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return nlohmann::json::parse(last);
}

}  // namespace evorof::testing
