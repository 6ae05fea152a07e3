// libFuzzer target: an organism file (best/organism.json) read as `evorof replay-organism`
// reads it before it simulates: nlohmann::json::parse, then ReadOrganismFile with the
// modules' controllers restored (experiments/locomotion/organism_environment.h). The world
// is not built or stepped. Bad input is nlohmann::json::exception (the command reports it
// as "not JSON") or evorof::Error; anything else is a finding.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evorof/common/error.h"
#include "experiments/locomotion/organism_environment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json organism = nlohmann::json::parse(text);
    std::vector<std::unique_ptr<evorof::Evolvable>> controllers;
    evorof::locomotion::ReadOrganismFile(organism, "fuzz.json", &controllers);
  } catch (const nlohmann::json::exception&) {
  } catch (const evorof::Error&) {
  }
  return 0;
}
