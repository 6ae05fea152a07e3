#include "evorof/engine/experiment.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "evorof/common/error.h"
#include "evorof/common/options.h"
#include "evorof/wrapper/external_wrapper.h"

namespace evorof {

namespace {

constexpr std::string_view kDefaultControllerType = "ann";

}  // namespace

void ApplyOverride(toml::table& table, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  auto fail = [&](const std::string& why) {
    throw Error(SourceLocation{"--set", 0, assignment}, why);
  };
  if (eq == std::string::npos || eq == 0) fail("expected section.key=value");
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const std::string& part : parts) {
    if (part.empty() || part.find_first_of(" \t\"'[]") != std::string::npos)
      fail("expected section.key=value");
  }
  // nodes parsed with the source kOverrideSource, moved in (a copy would lose the source), so
  // that errors about them name --set and not the file
  auto parse = [](const std::string& text) {
    return toml::parse(text, std::string_view(kOverrideSource));
  };
  toml::table* target = &table;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!target->contains(parts[i])) {
      toml::table made = parse("[t]");
      target->insert(parts[i], std::move(*made.get("t")));
    }
    target = target->get(parts[i])->as_table();
    if (!target) fail("'" + parts[i] + "' is not a table");
  }
  // a TOML value when it parses as one, else the text as a string
  toml::table snippet;
  try {
    snippet = parse("v = " + value);
  } catch (const toml::parse_error&) {
    std::string quoted = "v = \"";
    for (const char c : value) {
      if (c == '"' || c == '\\') {
        quoted.push_back('\\');
        quoted.push_back(c);
      } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
        char escape[8];
        std::snprintf(escape, sizeof(escape), "\\u%04x", static_cast<unsigned>(c));
        quoted.append(escape);
      } else {
        quoted.push_back(c);
      }
    }
    quoted.push_back('"');
    try {
      snippet = parse(quoted);
    } catch (const toml::parse_error&) {
      fail("not a TOML value or text");
    }
  }
  target->insert_or_assign(parts.back(), std::move(*snippet.get("v")));
}

namespace {

// "LEVEL[,MODULE=LEVEL]..." as SetLogLevels reads it, checked without applying it
void CheckLogLevels(const std::string& spec, const std::string& file) {
  static const std::vector<std::string> kLevels = {"trace", "debug",    "info", "warn",
                                                   "error", "critical", "off"};
  std::size_t start = 0;
  while (start <= spec.size()) {
    std::size_t end = spec.find(',', start);
    if (end == std::string::npos) end = spec.size();
    const std::string entry = spec.substr(start, end - start);
    const std::size_t eq = entry.find('=');
    const std::string level = eq == std::string::npos ? entry : entry.substr(eq + 1);
    if (std::find(kLevels.begin(), kLevels.end(), level) == kLevels.end() || eq == 0)
      throw Error(SourceLocation{file, 0, "run.log_level"},
                  "'" + entry +
                      "': expected LEVEL or MODULE=LEVEL with a level of trace, debug, "
                      "info, warn, error, critical, off");
    start = end + 1;
  }
}

}  // namespace

Experiment BuildExperiment(const toml::table& table, const std::string& file,
                           const ControllerMakeFunction& make_controller,
                           const ControllerLoadFunction& load_controller, bool check_only) {
  Experiment experiment;
  experiment.file = file;
  toml::table* resolved = &experiment.resolved;
  ConfigSection root(&table, file, "", resolved);
  EngineSettings& settings = experiment.settings;

  ConfigSection run = root.Section("run");
  RunSettings run_settings;
  ReadFields(run_settings, run);
  settings.seed = run_settings.seed;
  settings.checkpoint_interval_s = run_settings.checkpoint_interval_s;
  experiment.log_level = run_settings.log_level;
  experiment.distribution = run_settings.distribution;
  CheckLogLevels(experiment.log_level, file);
  run.Finish();

  // the environment: an external process or an in-process task
  ConfigSection environment = root.Section("environment");
  const std::string type = environment.RequiredString("type");
  const int workers = static_cast<int>(environment.Integer("workers", 1, 1, 256));
  if (type == "external") {
    ExternalSettings external;
    external.command = environment.RequiredString("command");
    external.workers = workers;
    external.timeout_s = environment.Number("timeout_s", 10.0, 0.001, 86400.0);
    external.tick_s = environment.Number("tick_s", 0.0, 0.0, 3600.0);
    external.max_episode_steps =
        environment.Integer("max_episode_steps", 10000000, 1, 1000000000000LL);
    external.max_episode_s = environment.Number("max_episode_s", 3600.0, 0.001, 1e7);
    environment.Finish();
    if (!check_only) experiment.wrapper = std::make_unique<ExternalWrapper>(external);
  } else {
    if (environment.Has("command"))
      throw Error(SourceLocation{file, 0, "environment.command"},
                  "only used with type = \"external\"");
    std::unique_ptr<Environment> task;
    task = EnvironmentRegistry::Instance().Make(type, environment, {settings.seed});
    environment.Finish();
    if (workers > 1 && task->carries_state())
      throw Error(SourceLocation{file, 0, "environment.workers"},
                  "this environment's episodes carry on from one another: they run in one "
                  "process (workers = 1)");
    if (workers == 1 || (check_only && load_controller)) {
      experiment.wrapper = std::make_unique<PlainWrapper>(std::move(task));
    } else if (!load_controller) {
      throw Error(SourceLocation{file, 0, "environment.workers"},
                  "worker processes need controllers that can be restored from their text");
    } else {
      experiment.wrapper =
          std::make_unique<ParallelPlainWrapper>(std::move(task), workers, load_controller);
    }
  }

  ConfigSection stop = root.Section("stop");
  FieldTable stop_fields{settings, [](EngineSettings& s, auto& v) { s.StopFields(v); }};
  ReadFields(stop_fields, stop);
  stop.Finish();

  ConfigSection evolution = root.Section("evolution");
  // an environment of several agents evolves one island per agent
  const int agents = experiment.wrapper ? experiment.wrapper->agents() : 1;
  settings.islands = agents;
  settings.placement = agents > 1 ? "on-board" : "off-board";
  FieldTable evolution_fields{settings, [](EngineSettings& s, auto& v) { s.EvolutionFields(v); }};
  ReadFields(evolution_fields, evolution);
  if (agents > 1 && settings.islands != agents)
    throw Error(evolution.Location("islands"),
                "the environment has " + std::to_string(agents) +
                    " agents, each evolving its own island: leave islands out or set " +
                    std::to_string(agents));
  if (settings.islands > std::max(1024, agents))
    throw Error(evolution.Location("islands"), "at most 1024 islands");
  Environment* task = experiment.wrapper ? experiment.wrapper->environment() : nullptr;
  if (settings.validated_finalists > 0 && (!task || !task->has_validation()))
    throw Error(evolution.Location("validated_finalists"),
                "the environment '" + type + "' has no validation (0: off)");
  if (settings.migrants > settings.population)
    throw Error(evolution.Location("migrants"),
                "at most the population (" + std::to_string(settings.population) + ")");
  evolution.Finish();

  ConfigSection selection = root.Section("selection");
  const std::string scheme = selection.String("type", "tournament");
  if (scheme == "cma_es" && settings.exploitation_generations == 0)
    throw Error(selection.Location("type"),
                "cma_es searches in EANT's exploitation phase: set [evolution] "
                "exploitation_generations to 1 or more (a number larger than the run: CMA-ES "
                "alone on the initial structure)");
  for (int i = 0; i < settings.islands; ++i)
    experiment.selections.push_back(MakeSelection(scheme, selection, settings.population));
  selection.Finish();

  ConfigSection fitness = root.Section("fitness");
  const std::string function =
      fitness.String("function", task ? task->default_fitness() : "reported");
  settings.fitness = FitnessByName(function, fitness.Location("function"));
  // metric:NAME of an in-process environment: one of the metrics it names (a misspelt name
  // would make every fitness -inf and the whole run a random walk)
  const std::string metric_prefix = "metric:";
  if (task && function.rfind(metric_prefix, 0) == 0) {
    const std::vector<std::string> metrics = task->metric_names();
    const std::string name = function.substr(metric_prefix.size());
    if (std::find(metrics.begin(), metrics.end(), name) == metrics.end()) {
      std::string known;
      for (const std::string& m : metrics) known.append(known.empty() ? "" : ", ").append(m);
      throw Error(
          fitness.Location("function"),
          "the environment '" + type + "' has no metric '" + name + "'" +
              (known.empty() ? std::string(": it reports none") : "; its metrics: " + known));
    }
  }
  settings.size_penalty = fitness.Number("size_penalty", 0.0, 0.0, 1e9);
  fitness.Finish();

  ConfigSection controller = root.Section("controller");
  const std::string controller_type = controller.String(
      "type", task ? task->default_controller() : std::string(kDefaultControllerType));
  if (!experiment.wrapper) {
    root.Finish();  // a check of an external environment's experiment
    return experiment;
  }
  experiment.prototype = make_controller(controller_type, controller, experiment.wrapper->shape());
  controller.Finish();
  if (task)
    task->CheckController(*experiment.prototype, SourceLocation{file, 0, "controller.type"});

  root.Finish();
  return experiment;
}

Experiment LoadExperiment(const std::string& path, const ExperimentOptions& options,
                          const ControllerMakeFunction& make_controller,
                          const ControllerLoadFunction& load_controller) {
  toml::table table = ParseTomlFile(path);
  for (const std::string& assignment : options.overrides) ApplyOverride(table, assignment);
  if (options.seed) {
    if (*options.seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      throw Error(SourceLocation{"--seed", 0, ""}, "must be an integer in [0, 2^63 - 1]");
    ApplyOverride(table, "run.seed=" + std::to_string(*options.seed));
  }
  return BuildExperiment(table, path, make_controller, load_controller, options.check_only);
}

}  // namespace evorof
