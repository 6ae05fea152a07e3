#include "evorof/app/commands.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "evorof/common/error.h"
#include "evorof/common/files.h"
#include "evorof/common/interrupt.h"
#include "evorof/common/log.h"
#include "evorof/common/progress.h"
#include "evorof/control/evolvable.h"
#include "evorof/engine/distributed.h"
#include "evorof/engine/distributed_wrapper.h"
#include "evorof/engine/engine.h"
#include "evorof/engine/experiment.h"
#include "evorof/engine/run_directory.h"

namespace evorof {
namespace {

// rank 0's last words when the launcher ends the job (a rank died or the job was cancelled)
char stopped_message[4096];
std::size_t stopped_length = 0;

extern "C" void StoppedByLauncher(int signal) {
  if (stopped_length > 0) (void)!write(2, stopped_message, stopped_length);
  _exit(128 + signal);
}

void SayHowToResume(const std::string& directory, int ranks) {
  std::string text = "evorof: the MPI job ended before the run in ";
  text.append(directory)
      .append(
          " finished (a rank failed or the job was stopped: the launcher's message names "
          "it); continue it from its last checkpoint with: mpirun -np ")
      .append(std::to_string(ranks))
      .append(" evorof run --resume ")
      .append(directory)
      .append("\n");
  stopped_length = std::min(text.size(), sizeof stopped_message);
  std::memcpy(stopped_message, text.data(), stopped_length);
  struct sigaction action = {};
  action.sa_handler = StoppedByLauncher;
  sigemptyset(&action.sa_mask);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGHUP, &action, nullptr);
}

// "islands 0-3", "island 4" or "no island"
std::string OwnedIslands(int islands, int rank, int ranks) {
  int first = -1, last = -1;
  for (int i = 0; i < islands; ++i) {
    if (IslandOwner(i, islands, ranks) != rank) continue;
    if (first < 0) first = i;
    last = i;
  }
  if (first < 0) return "no island";
  if (first == last) return "island " + std::to_string(first);
  return "islands " + std::to_string(first) + "-" + std::to_string(last);
}

}  // namespace

int RunCommand(const RunOptions& options) {
  const RunOutcome outcome = RunExperiment(options);
  if (!outcome.summary.empty()) WriteStdout(outcome.summary + "\n");
  if (!outcome.message.empty()) WriteStderr(outcome.message + "\n");
  return outcome.exit_code;
}

RunOutcome RunExperiment(const RunOptions& options) {
  const bool resume = !options.resume.empty();
  if (resume && (!options.experiment.empty() || options.seed || !options.out.empty() ||
                 !options.overrides.empty() || options.force))
    throw Error(SourceLocation{"--resume", 0, ""},
                "a resumed run takes everything from its directory: give no experiment file, "
                "--seed, --out, --set or --force");
  if (!resume && options.experiment.empty())
    throw Error(SourceLocation{"run", 0, ""}, "give an experiment file or --resume DIR");
  // under mpirun every rank runs the engine (its own islands, or all of them); rank 0 alone
  // writes the run directory (docs/distributed.md)
  const int rank = distributed::Rank(), ranks = distributed::Size();
  // Ctrl-C and SIGTERM stop a run of one process at the end of a generation, resumable (over
  // MPI ranks the launcher ends the job; --resume continues it from its checkpoint)
  if (ranks == 1 && options.terminal) CatchInterrupts();
  const bool quiet = options.quiet || !options.terminal;
  RunOutcome outcome;
  const std::string file = resume ? options.resume + "/config.toml" : options.experiment;
  nlohmann::json checkpoint;
  // rank 0 makes (or, resumed, opens) the run directory and holds its lock: one writer
  std::optional<RunDirectory> directory;
  if (resume) {
    if (!std::filesystem::is_directory(options.resume))
      throw Error(SourceLocation{options.resume, 0, ""}, "no such run directory");
    if (!std::filesystem::is_regular_file(file))
      throw Error(SourceLocation{options.resume, 0, ""}, "not a run directory: no config.toml");
    // a finished run is left alone
    const std::string summary_path = options.resume + "/summary.json";
    if (std::filesystem::is_regular_file(summary_path)) {
      const nlohmann::json summary = nlohmann::json::parse(ReadFile(summary_path), nullptr, false);
      if (!summary.is_discarded() && RunDirectory::Finished(summary)) {
        Logger("engine")->info("{} has finished: nothing to resume", options.resume);
        if (rank == 0) outcome.summary = summary.dump();
        return outcome;
      }
    }
    // read by rank 0 and handed to the others: rank 0 may rewrite it soon
    std::string text, error;
    if (rank == 0) {
      try {
        // locked before the checkpoint is read: a run still writing it is refused
        directory.emplace(RunDirectory::Existing(options.resume));
        checkpoint = RunDirectory::ReadCheckpoint(options.resume);
        text = checkpoint.dump();
      } catch (const Error& e) {
        error = e.what();
      }
    }
    error = distributed::Broadcast(error);
    if (!error.empty()) throw Error(error);
    text = distributed::Broadcast(text);
    if (rank != 0) checkpoint = nlohmann::json::parse(text);
    if (checkpoint.is_null())
      throw Error(SourceLocation{options.resume, 0, ""},
                  "no checkpoint.json: the run stopped before its first generation was bred, or "
                  "its environment cannot be resumed; start it anew");
  }
  ExperimentOptions experiment_options;
  experiment_options.seed = options.seed;
  experiment_options.overrides = options.overrides;
  Experiment experiment =
      LoadExperiment(file, experiment_options, FactoryControllers(), FactoryLoader());
  const std::uint64_t seed = experiment.settings.seed;
  Environment* environment = experiment.wrapper->environment();
  const bool carries_state = environment && environment->carries_state();
  if (ranks > 1 && carries_state)
    throw Error(SourceLocation{file, 0, "environment"},
                "this environment's episodes carry on from one another: they run in one "
                "process, not over " +
                    std::to_string(ranks) + " MPI ranks");
  // auto: static shares where they are even (every rank owns islands, or episodes of
  // several agents in blocks sized to the ranks' speeds), the farm for the rest
  const bool by_islands =
      experiment.distribution == "islands" ||
      (experiment.distribution == "auto" &&
       (experiment.wrapper->agents() > 1 || experiment.settings.islands >= ranks));
  // islands of one agent each: every rank runs only the islands it owns (the engine's
  // SpreadIslands, below); otherwise every rank runs the whole engine and this wrapper
  // spreads the episodes (under mpirun -np 1 too: its log then has the wrapper's times)
  const bool spread_islands =
      distributed::Joined() && !carries_state && by_islands && experiment.wrapper->agents() == 1;
  if (distributed::Joined() && !carries_state && !spread_islands) {
    experiment.wrapper = std::make_unique<DistributedWrapper>(
        std::move(experiment.wrapper),
        by_islands ? DistributedWrapper::Mode::kIslands : DistributedWrapper::Mode::kEvaluations,
        experiment.settings.islands);
  }
  std::string out = resume ? options.resume : options.out;
  if (out.empty() && rank == 0) {
    // runs/<experiment>[-<morphology>]-seed<N>[-2, -3, ...]: never a directory holding a run
    std::string base("runs/");
    base.append(std::filesystem::path(options.experiment).stem().string());
    if (auto morphology = experiment.resolved["environment"]["morphology"].value<std::string>())
      base.append("-").append(std::filesystem::path(*morphology).stem().string());
    base.append("-seed").append(std::to_string(seed));
    out = RunDirectory::UnusedPath(base);
    if (!quiet) WriteStderr(std::string("evorof: run directory ").append(out).append("\n"));
  }
  out = distributed::Broadcast(out);
  // rank 0 makes the directory of a new run; an error there is every rank's
  if (!resume) {
    std::string error;
    if (rank == 0) {
      try {
        directory.emplace(out, options.force ? ExistingRun::kReplace : ExistingRun::kRefuse);
        directory->WriteConfig(experiment.resolved);
      } catch (const Error& e) {
        error = e.what();
      }
    }
    error = distributed::Broadcast(error);
    if (!error.empty()) throw Error(error);
  }
  try {
    SetLogLevels(experiment.log_level);
    // log.txt gets the configured level; the terminal warnings and errors (a library caller's
    // console sink, SetConsoleSink, is left as the caller set it)
    if (options.terminal) SetConsoleLogLevel(spdlog::level::warn);
    // log.txt from rank 0, log-rank-R.txt from each other rank
    SetLogFile(rank == 0 ? directory->log_path()
                         : out + "/log-rank-" + std::to_string(rank) + ".txt");
    Logger("engine")->info("experiment {} -> {}{}", file, out, resume ? " (resumed)" : "");
    if (ranks > 1) Logger("engine")->info("MPI: {}", distributed::Describe());
    if (ranks > 1 && rank == 0) SayHowToResume(out, ranks);

    Engine engine(experiment.settings, std::move(experiment.selections), *experiment.wrapper,
                  *experiment.prototype, directory ? &*directory : nullptr);
    if (spread_islands) {
      RankGroup group;
      group.rank = rank;
      group.size = ranks;
      group.name = distributed::Describe();
      group.all_gather = [](const std::string& text) { return distributed::AllGather(text); };
      group.gather = [](const std::string& text) { return distributed::Gather(text); };
      group.broadcast = [](const std::string& text) { return distributed::Broadcast(text); };
      group.error_is_collective = [] { distributed::SetErrorsCollective(true); };
      engine.SpreadIslands(std::move(group), FactoryLoader());
      Logger("engine")->info("islands over {} ranks: this rank owns {}", ranks,
                             OwnedIslands(experiment.settings.islands, rank, ranks));
    }
    if (resume) engine.Resume(std::move(checkpoint), FactoryLoader());
    auto last_line = std::chrono::steady_clock::now() - std::chrono::hours(1);
    // the ETA: the time to the nearer of max_evaluations and max_generations at the pace since
    // the first generation this process reported (a resumed run's too)
    std::optional<GenerationStats> first_stats;
    auto first_time = std::chrono::steady_clock::now();
    const EngineSettings& limits = experiment.settings;
    auto print = [&](const GenerationStats& stats) {
      double mean = 0.0;
      for (double m : stats.island_mean) mean += m;
      if (!stats.island_mean.empty()) mean /= static_cast<double>(stats.island_mean.size());
      double share = 0.0;  // of what is left from the first line to the nearer limit
      if (first_stats) {
        auto part = [](std::int64_t now, std::int64_t first, std::int64_t limit) {
          return limit > first
                     ? static_cast<double>(now - first) / static_cast<double>(limit - first)
                     : 0.0;
        };
        share = std::min(
            1.0, std::max(part(stats.evaluations, first_stats->evaluations, limits.max_evaluations),
                          part(stats.generation, first_stats->generation, limits.max_generations)));
      }
      const std::string eta =
          Eta(std::chrono::duration<double>(std::chrono::steady_clock::now() - first_time).count(),
              share, 1.0 - share);
      std::fprintf(
          stderr, "generation %lld  evaluations %lld  best %.6g  mean %.6g  %.0f eval/s%s%s\n",
          static_cast<long long>(stats.generation), static_cast<long long>(stats.evaluations),
          stats.best, mean, stats.evaluations_per_second, eta.empty() ? "" : "  ", eta.c_str());
    };
    GenerationStats last_stats;
    bool last_printed = true;
    const bool progress = !quiet && rank == 0;  // from rank 0 only
    if (progress || options.progress) {
      // at most two lines a second, and the last generation's line at the end
      engine.set_progress([&](const GenerationStats& stats) {
        if (options.progress) options.progress(stats);
        if (!progress) return;
        const auto now = std::chrono::steady_clock::now();
        if (!first_stats) {
          first_stats = stats;
          first_time = now;
        }
        last_stats = stats;
        last_printed = now - last_line >= std::chrono::milliseconds(500);
        if (last_printed) {
          last_line = now;
          print(stats);
        }
      });
    }
    // from here an error may be this rank's alone (its disk): it ends the job
    distributed::SetErrorsCollective(false);
    const RunSummary summary = engine.Run();
    distributed::SetErrorsCollective(true);
    if (progress && !last_printed) print(last_stats);
    SetLogFile("");
    if (rank == 0)
      outcome.summary =
          summary.ToJson(seed).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    if (summary.stop_reason == "interrupted") {
      const bool resumable =
          directory && std::filesystem::is_regular_file(directory->path() + "/checkpoint.json");
      if (rank == 0 && resumable)
        outcome.message = "evorof: interrupted; `evorof run --resume " + directory->path() +
                          "` continues the run";
      else if (rank == 0 && directory)
        outcome.message = "evorof: interrupted; " + directory->path() +
                          " cannot be resumed (its environment's episodes carry on from one "
                          "another)";
      outcome.exit_code = InterruptedExitCode();
      return outcome;
    }
    // evaluated, and not one finite fitness: every simulation diverged (a diverged window is
    // worth -inf), which is no result
    if (summary.evaluations > 0 && !std::isfinite(summary.best_fitness)) {
      if (rank == 0)
        outcome.message = "evorof: " + out + ": no evaluation gave a finite fitness: all " +
                          std::to_string(summary.evaluations) + " diverged";
      outcome.exit_code = kExitDiverged;
      return outcome;
    }
  } catch (const std::exception& e) {
    SetLogFile("");
    // the engine writes the summary of a run it stopped; before or beyond it, this one
    if (directory && !directory->summary_written()) {
      try {
        directory->WriteSummary({{"stop_reason", "error"}, {"error", e.what()}, {"seed", seed}});
      } catch (const std::exception&) {
        // the directory cannot take it (a full disk): the first error is the one to report
      }
    }
    throw;
  }
  return outcome;
}

std::vector<std::vector<double>> ReadNumberCsv(const std::string& path, int columns) {
  return ParseNumberCsv(ReadFile(path), path, columns);
}

std::vector<std::vector<double>> ParseNumberCsv(const std::string& text, const std::string& path,
                                                int columns) {
  std::istringstream in(text);
  std::vector<std::vector<double>> rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<double> row;
    std::vector<std::string> cells;
    std::stringstream cells_in(line);
    std::string cell;
    while (std::getline(cells_in, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    bool numeric = true, words = true;  // every cell a finite number; no cell a number
    for (const std::string& c : cells) {
      const char* begin = c.c_str();
      char* end = nullptr;
      const double v = std::strtod(begin, &end);
      if (end != begin) words = false;  // "nan" and "inf" too: they are no column names
      while (end && (*end == ' ' || *end == '\t')) ++end;
      if (end == begin || *end != '\0' || !std::isfinite(v)) numeric = false;
      if (numeric) row.push_back(v);
    }
    // the first line may be a header: names, none of them a number
    if (words && rows.empty() && number == 1) continue;
    if (!numeric)
      throw Error(SourceLocation{path, number, ""},
                  "expected " + std::to_string(columns) + " finite numbers separated by commas");
    if (static_cast<int>(row.size()) != columns)
      throw Error(
          SourceLocation{path, number, ""},
          "expected " + std::to_string(columns) + " values, got " + std::to_string(row.size()));
    rows.push_back(std::move(row));
  }
  return rows;
}

int ReplayCommand(const ReplayOptions& options) {
  const std::string text = ReadFile(options.genome);
  std::unique_ptr<Evolvable> controller = ControllerFactory::Instance().Load(text, options.genome);
  const ControllerShape shape = controller->shape();
  const auto rows = ReadNumberCsv(options.inputs, shape.inputs);
  CheckNotAnInput(options.out, "--out", {options.genome, options.inputs});

  // 0 is "not given" (an untimed controller needs none); anything else a real tick
  if (options.dt_s != 0 &&
      !(std::isfinite(options.dt_s) && options.dt_s > 0 && options.dt_s <= 3600))
    throw Error(SourceLocation{"--dt", 0, ""}, "must be a number of seconds in (0, 3600]");
  if (controller->keeps_time() && !(options.dt_s > 0))
    throw Error(SourceLocation{"--dt", 0, ""},
                "a '" + controller->type() +
                    "' controller keeps time: give the control tick in seconds (e.g. --dt 0.005)");
  // the brain's probes (a spiking network's spikes per neuron, a cpg's phase) follow the outputs
  const std::unique_ptr<Brain> brain = controller->MakeBrain();
  const std::vector<std::string> probes = brain->probe_names();
  std::ostringstream csv;
  csv << "step";
  for (int k = 0; k < shape.outputs; ++k) csv << ",y" << k;
  for (const std::string& name : probes) csv << ',' << name;
  csv << '\n';
  std::vector<double> outputs(static_cast<std::size_t>(shape.outputs));
  std::vector<double> probed(probes.size());
  char number[40];
  std::string diverged;  // the first non-finite output: its step and output
  for (std::size_t step = 0; step < rows.size(); ++step) {
    std::fill(outputs.begin(), outputs.end(), 0.0);
    brain->Step(options.dt_s, rows[step], outputs);
    brain->Probe(probed);
    for (std::size_t k = 0; k < outputs.size() && diverged.empty(); ++k) {
      if (!std::isfinite(outputs[k])) {
        std::snprintf(number, sizeof number, "%g", outputs[k]);
        diverged = FormatError(SourceLocation{options.inputs, 0, ""},
                               "step " + std::to_string(step) + ": non-finite output y" +
                                   std::to_string(k) + " (" + number + ")");
      }
    }
    if (!diverged.empty()) break;
    csv << step;
    for (double y : outputs) {
      std::snprintf(number, sizeof number, "%.17g", y);
      csv << ',' << number;
    }
    for (double v : probed) {
      std::snprintf(number, sizeof number, "%.17g", v);
      csv << ',' << number;
    }
    csv << '\n';
  }
  if (options.out.empty()) {
    WriteStdout(csv.str());
  } else {
    WriteFile(options.out, csv.str());
  }
  if (!diverged.empty()) {
    std::fprintf(stderr, "evorof: replay: %s\n", diverged.c_str());
    return kExitDiverged;
  }
  return kExitOk;
}

}  // namespace evorof
