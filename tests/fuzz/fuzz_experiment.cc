// libFuzzer target: an experiment file (evorof/engine/experiment.h) parsed with toml::parse
// and built by BuildExperiment with the registered controller types, as `evorof run` reads
// it, with the built-in environments (xor, pole_*) and the experiments' (organism,
// target_zone, collision_avoidance, coordinated_pair: their files resolve from the current
// directory, the repository root in tools/fuzz). Bad input is toml::parse_error or
// evorof::Error; anything else is a finding. Two configurations are left out because they
// start processes: type = "external" (runs its command through /bin/sh) is skipped, and
// without a controller loader workers > 1 is an evorof::Error before any fork.

#include <cstddef>
#include <cstdint>
#include <string>

#include <toml++/toml.h>

#include "evorof/common/error.h"
#include "evorof/engine/experiment.h"
#include "evorof/wrapper/environment.h"
#include "experiments/environments.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const evorof::ControllerMakeFunction make = [] {
    evorof::RegisterExperimentEnvironments();
    return evorof::FactoryControllers();
  }();
  try {
    const toml::table table = toml::parse(text);
    if (const auto* environment = table["environment"].as_table()) {
      if (const auto* type = environment->get("type"); type && type->is_string() &&
                                                       type->value<std::string>() == "external")
        return 0;
    }
    evorof::BuildExperiment(table, "fuzz.toml", make);
  } catch (const toml::parse_error&) {
  } catch (const evorof::Error&) {
  }
  return 0;
}
