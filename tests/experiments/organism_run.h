#pragma once
// Test helpers: organism experiments loaded and evolved as `evorof run` does
// (the organism environment registered, the engine running the experiment).

#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "evorof/engine/engine.h"
#include "evorof/engine/experiment.h"
#include "evorof/engine/run_directory.h"
#include "experiments/environments.h"
#include "experiments/locomotion/organism_environment.h"

namespace evorof::locomotion::testing {

/// The organism environment of an experiment.
inline OrganismEnvironment& Organism(Experiment& e) {
  return dynamic_cast<OrganismEnvironment&>(*e.wrapper->environment());
}

/// Loads an experiment file with `options`.
inline Experiment Load(const std::string& path, const ExperimentOptions& options = {}) {
  RegisterExperimentEnvironments();
  return LoadExperiment(path, options, FactoryControllers(), FactoryLoader());
}

/// Evolves `e` into `directory` (may be null); the summary JSON.
inline nlohmann::json RunOrganism(Experiment e, RunDirectory* directory) {
  Engine engine(e.settings, std::move(e.selections), *e.wrapper, *e.prototype, directory);
  return engine.Run().ToJson(e.settings.seed);
}

}  // namespace evorof::locomotion::testing
