#pragma once
// When a run stops (the [stop] keys, docs/configuration.md): one set of rules for a run in
// one process and a run whose islands are spread over ranks, applied where a batch of
// episodes ends and where a generation ends.
//
// A batch ends at its first evaluation that solves the task or spends the evaluation budget,
// in job order (an episode's agents in agent order; over ranks, rank 0's episodes first): the
// islands take in the evaluations up to it and no further.

#include <cstddef>
#include <cstdint>
#include <string>

#include "evorof/engine/run_summary.h"

namespace evorof {

/// Where this process's part of a batch ends (StopRules, above): the evaluations it takes in.
struct BatchCut {
  std::size_t episodes = 0;     ///< episodes taken in, the last one perhaps in part
  std::size_t last_agents = 0;  ///< agents taken in of the last episode
  std::int64_t evaluations = 0;  ///< evaluations among them
  bool solves = false;           ///< the last evaluation taken solves the task
  bool spends_budget = false;    ///< the last evaluation taken is the budget's last
};

/// Where the whole batch ends (every rank's cut, in rank order, to the first that solves or
/// failed): what this process takes in, and what the batch comes to.
struct BatchPlan {
  BatchCut own;                  ///< this process's part (nothing after the end)
  std::int64_t evaluations = 0;  ///< the batch's evaluations, every rank's
  bool solved = false;           ///< an evaluation of the batch solves the task
  bool failed = false;           ///< an evaluation of the batch failed (every rank stops)
  std::string error;             ///< the first failure in job order
};

class StopRules {
 public:
  StopRules(double fitness_threshold, std::int64_t max_evaluations,
            std::int64_t max_generations)
      : fitness_threshold_(fitness_threshold),
        max_evaluations_(max_evaluations),
        max_generations_(max_generations) {}

  /// The task's own criteria: an evaluation solves it only with its success too
  /// (Environment::has_success_criterion), or only by passing the champion test.
  void SetTask(bool needs_success, bool has_champion_test) {
    needs_success_ = needs_success;
    has_champion_test_ = has_champion_test;
  }
  bool has_champion_test() const { return has_champion_test_; }

  /// Evaluations the budget still allows after `evaluations`.
  std::int64_t Remaining(std::int64_t evaluations) const;
  /// True when an evaluation of `fitness` (and the task's `success`) solves the task.
  bool Solves(double fitness, bool success) const;
  /// True when the `evaluations`-th evaluation spends the budget.
  bool SpendsBudget(std::int64_t evaluations) const { return evaluations >= max_evaluations_; }
  /// True when an evaluation of `fitness` goes on to the generation's champion test.
  bool ChampionCandidate(double fitness) const {
    return has_champion_test_ && fitness >= fitness_threshold_;
  }

  /// After a batch that `summary` counts in (its evaluations the batch's last): the stop it
  /// comes to, in `summary` (solved, stop_reason); `jobs` episodes were handed out over all
  /// ranks. Returns true when the run stops.
  bool AfterBatch(const BatchPlan& plan, std::int64_t jobs, RunSummary& summary) const;
  /// A champion test passed: the task is solved at `summary`'s evaluations.
  void Solved(RunSummary& summary) const;
  /// After a generation ends: true (and the stop reason) when it was the last one allowed.
  bool AfterGeneration(RunSummary& summary) const;

 private:
  double fitness_threshold_;
  std::int64_t max_evaluations_;
  std::int64_t max_generations_;
  bool needs_success_ = false;
  bool has_champion_test_ = false;
};

}  // namespace evorof
