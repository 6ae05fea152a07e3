#pragma once
// An experiment file (TOML) turned into a ready engine: settings, wrapper,
// controller prototype and selection schemes (docs/configuration.md).

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "evorof/control/evolvable.h"
#include "evorof/engine/engine.h"
#include "evorof/engine/selection.h"
#include "evorof/wrapper/parallel_plain_wrapper.h"
#include "evorof/wrapper/wrapper.h"

namespace evorof {

/// Makes the prototype controller of `type` from the [controller] section.
using ControllerMakeFunction = std::function<std::unique_ptr<Evolvable>(
    const std::string& type, ConfigSection& config, const ControllerShape& shape)>;

/// The registered controller types (ControllerFactory::Instance()).
ControllerMakeFunction FactoryControllers();
/// Restores controllers of the registered types (ControllerFactory::Load).
ControllerLoadFunction FactoryLoader();

/// The [run] keys, each once (evorof/common/options.h; docs/configuration.md's table).
struct RunSettings {
  std::uint64_t seed = 1;
  std::string log_level = "info";
  double checkpoint_interval_s = 1.0;
  std::string distribution = "auto";
  template <class Visitor>
  void Fields(Visitor& v) {
    v.Integer("seed", seed, 0, std::numeric_limits<std::int64_t>::max(),
              "the run's one seed; every random stream is derived from it (below)");
    v.Text("log_level", log_level,
           "levels of `log.txt`: `LEVEL[,MODULE=LEVEL]...` with levels `trace`, `debug`, "
           "`info`, `warn`, `error`, `critical`, `off`, by default and per module "
           "(`\"info,wrapper=debug\"`; modules `engine`, `wrapper`, ...); the terminal shows "
           "warnings and errors only");
    v.Number("checkpoint_interval_s", checkpoint_interval_s, 0.0, 1e9,
             "checkpoint.json is rewritten at the end of a generation when this many seconds "
             "have passed since the last one (0: every generation), and after the initial "
             "population is made; a resumed run writes the same files whichever checkpoint it "
             "starts from (docs/run-directory.md)");
    v.Choice("distribution", distribution, {"auto", "islands", "evaluations"},
             "under `mpirun` (docs/distributed.md): `islands` each rank owns a block of "
             "islands, breeds and evaluates them, and migrants cross ranks as text (episodes of "
             "several agents: every rank runs every island and evaluates a block of the episodes "
             "sized to its speed); `evaluations` rank 0 hands out episodes to the ranks that are "
             "free; `auto` islands when episodes have several agents or there are at least as "
             "many islands as ranks, else evaluations; the results are the same");
  }
};

struct ExperimentOptions {
  std::optional<std::uint64_t> seed;   ///< replaces [run] seed
  std::vector<std::string> overrides;  ///< "section.key=value", applied in order
  /// only checks the configuration: no worker process or external command is started (the
  /// wrapper is in-process, or null for an external environment, whose controller is then
  /// left unchecked: its shape comes from the command)
  bool check_only = false;
};

struct Experiment {
  std::string file;
  toml::table resolved;  ///< every key with the value used
  EngineSettings settings;
  std::string log_level;
  std::string distribution;  ///< RunSettings::distribution
  std::unique_ptr<Wrapper> wrapper;
  std::unique_ptr<Evolvable> prototype;
  std::vector<std::unique_ptr<Selection>> selections;  ///< one per island
};

/// Sets `assignment` ("stop.max_evaluations=500") in `table`; the value is
/// read as a TOML value, or as a string when it is not one. Throws
/// evorof::Error for a malformed assignment.
void ApplyOverride(toml::table& table, const std::string& assignment);

/// Reads an experiment table (`file` names it in errors). Throws evorof::Error
/// for unknown keys, values out of range and unknown types. `load_controller`
/// restores controllers in worker processes (in-process environments with
/// workers > 1); without it such a configuration is an error. `check_only`: see
/// ExperimentOptions.
Experiment BuildExperiment(const toml::table& table, const std::string& file,
                           const ControllerMakeFunction& make_controller,
                           const ControllerLoadFunction& load_controller = nullptr,
                           bool check_only = false);

/// Parses `path`, applies `options`, builds the experiment.
Experiment LoadExperiment(const std::string& path, const ExperimentOptions& options,
                          const ControllerMakeFunction& make_controller,
                          const ControllerLoadFunction& load_controller = nullptr);

}  // namespace evorof
