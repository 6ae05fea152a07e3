// libFuzzer target: the files `evorof sweep` reads (experiments/app/sweep.h). The first byte
// chooses which, the rest is the file:
//  - even: a sweep file, toml::parse then ReadSweep as experiments/fuzz.toml (its experiment
//    and morphology paths resolve from experiments/, the repository root being the current
//    directory in tools/fuzz); every morphology and treatment is read as its runs read it,
//    nothing is run
//  - odd: a sweep directory's sweep.json, checked by CheckSweepRecord against the record of
//    a sweep of experiments/xor.toml (kRuns)
// Bad input is toml::parse_error or evorof::Error; anything else is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "evorof/common/error.h"
#include "evorof/wrapper/environment.h"
#include "experiments/app/sweep.h"
#include "experiments/environments.h"

namespace {

// the sweep whose sweep.json the odd inputs are: two treatments, seeds 1 and 2
const nlohmann::json& Identity() {
  static const nlohmann::json identity = [] {
    evorof::SweepPlan plan;
    plan.experiment = "experiments/xor.toml";
    for (const char* treatment : {"small", "large"})
      for (std::uint64_t seed : {1, 2}) {
        evorof::SweepRun run;
        run.morphology = "base";
        run.treatment = treatment;
        run.overrides = {std::string("evolution.population=") +
                         (treatment[0] == 's' ? "10" : "50")};
        run.seed = seed;
        run.directory =
            std::string("out/runs/base/") + treatment + "/seed-" + std::to_string(seed);
        plan.runs.push_back(run);
      }
    return evorof::SweepIdentity(plan);
  }();
  return identity;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool registered = [] {
    evorof::RegisterExperimentEnvironments();
    return true;
  }();
  (void)registered;
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] % 2 == 0) {
      const toml::table table = toml::parse(text);
      evorof::ReadSweep(table, "experiments/fuzz.toml", "fuzz-out");
    } else {
      evorof::CheckSweepRecord(text, "out/sweep.json", Identity());
    }
  } catch (const toml::parse_error&) {
  } catch (const evorof::Error&) {
  }
  return 0;
}
