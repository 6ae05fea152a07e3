#include "evorof/engine/stop_rules.h"

#include <algorithm>

#include "evorof/common/log.h"

namespace evorof {

std::int64_t StopRules::Remaining(std::int64_t evaluations) const {
  return max_evaluations_ - evaluations;
}

bool StopRules::Solves(double fitness, bool success) const {
  return fitness >= fitness_threshold_ && (!needs_success_ || success) && !has_champion_test_;
}

void StopRules::Solved(RunSummary& summary) const {
  summary.solved = true;
  summary.solved_at_evaluation = summary.evaluations;
  summary.stop_reason = "fitness_threshold";
}

bool StopRules::AfterBatch(const BatchPlan& plan, std::int64_t jobs, RunSummary& summary) const {
  if (plan.solved) {
    Solved(summary);
    return true;
  }
  if (SpendsBudget(summary.evaluations)) {
    summary.stop_reason = "max_evaluations";
    return true;
  }
  if (!plan.failed && jobs > 0 && plan.evaluations == 0) {
    // no agent took part: nothing can evolve any more
    summary.stop_reason = "no_agents";
    Logger("engine")->warn("no agent took part in the last episodes: the run stops");
    return true;
  }
  return false;
}

bool StopRules::AfterGeneration(RunSummary& summary) const {
  if (summary.generations < max_generations_) return false;
  summary.stop_reason = "max_generations";
  return true;
}

}  // namespace evorof
