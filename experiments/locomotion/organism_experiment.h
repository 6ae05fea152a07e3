#pragma once
// An organism locomotion experiment: the experiment file read into settings,
// and the on-board and off-board evolution runs (docs/locomotion.md).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include "evorof/control/evolvable.h"
#include "evorof/engine/run_directory.h"
#include "experiments/locomotion/organism_world.h"

namespace evorof::locomotion {

struct OrganismExperiment {
  std::string file;
  toml::table resolved;  ///< every key with the value used
  std::uint64_t seed = 1;
  std::string log_level = "info";
  WorldOptions world;
  FitnessOptions fitness;
  bool onboard = true;  ///< every module evolves its own island (else one central engine)
  bool online = false;  ///< never reset between windows
  int population = 10;  ///< per module
  int generations = 30;
  int ticks = 800;                  ///< counted control ticks per evaluation window
  int settle_ticks = 0;             ///< uncounted ticks at the start of each window
  int failure_module = -1;          ///< module that fails (-1: none) ...
  std::int64_t failure_window = 0;  ///< ... before this window (0-based, over the run)
  std::string selection_type = "generational";
  toml::table selection;                 ///< the [selection] table (read once per module)
  std::unique_ptr<Evolvable> prototype;  ///< the configured cpg controller
};

/// Reads an experiment table (`file` names it in errors); throws evorof::Error
/// for unknown keys, values out of range, a bad morphology.
OrganismExperiment BuildOrganismExperiment(const toml::table& table, const std::string& file);

/// Parses `path`, sets the seed (when given), applies "key.path=value" overrides, builds.
OrganismExperiment LoadOrganismExperiment(const std::string& path,
                                          std::optional<std::uint64_t> seed,
                                          const std::vector<std::string>& overrides);

/// Once per generation (after every module finished it).
struct OrganismProgress {
  std::int64_t generation = 0;
  std::int64_t evaluations = 0;
  double best = 0.0;                ///< best fitness so far over all modules
  std::vector<double> module_mean;  ///< mean fitness of each module's population
  std::vector<double> module_best;  ///< best fitness in each module's population
  double ticks_per_second = 0.0;
};

struct OrganismResult {
  nlohmann::json summary;                        ///< what summary.json holds
  std::vector<std::unique_ptr<Evolvable>> best;  ///< best controller of every module (null: none)
};

/// Evolves (on-board or off-board as configured), runs the final best
/// organism and writes the run directory when `directory` is not null.
OrganismResult RunOrganism(const OrganismExperiment& experiment, RunDirectory* directory,
                           const std::function<void(const OrganismProgress&)>& progress = {});

/// What best/organism.json holds: everything needed to re-simulate the best organism.
nlohmann::json OrganismFile(const OrganismExperiment& experiment,
                            const std::vector<std::unique_ptr<Evolvable>>& best);

/// Re-simulates an organism file for `ticks` control ticks from a reset;
/// returns {displacement_m, speed_m_per_s, ...}; fills `trace` when not null.
/// `prepare` (when set) sees the world before the first tick, e.g. to attach an observer.
nlohmann::json ReplayOrganismFile(const nlohmann::json& organism, const std::string& source,
                                  long ticks, Trace* trace,
                                  const std::function<void(OrganismWorld&)>& prepare = {});

}  // namespace evorof::locomotion
