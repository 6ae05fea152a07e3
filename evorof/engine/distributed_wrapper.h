#pragma once
// The wrapper of a run over the ranks of an MPI job (docs/distributed.md).
//
// Every rank runs the same engine on the same seed, so every rank holds every
// island and the same episodes to evaluate; this wrapper decides which rank
// evaluates which episode and gives every rank the records of all of them,
// in job order. The engines stay identical (their budgets, stop criteria,
// migrations and champion tests with them) and the records are those of one
// process: the results do not depend on the number of ranks.
//
// "islands": the episodes of island i are evaluated by rank IslandOwner(i) (its
// own wrapper may fork workers), then every rank gathers the records of all (one
// MPI_Allgatherv per batch). Episodes of several agents (one controller from every
// island) are cut into one block per rank, in job order, each in proportion to the
// episodes per second that rank managed so far (unequal cores or hosts get unequal
// shares). (`evorof run` with islands of one agent each does not use this wrapper:
// there each rank runs only its own islands, Engine::SpreadIslands.)
// "evaluations": rank 0 hands out episodes one at a time to the ranks that are
// free (evaluating some itself between their answers when there are at most 4
// ranks), then broadcasts the records.

#include <memory>
#include <string>
#include <vector>

#include "evorof/wrapper/wrapper.h"

namespace evorof {

class DistributedWrapper : public Wrapper {
 public:
  enum class Mode { kIslands, kEvaluations };
  /// Evaluates on this rank through `local`; `islands` of the engine (kIslands).
  DistributedWrapper(std::unique_ptr<Wrapper> local, Mode mode, int islands);

  std::string description() const override;
  ControllerShape shape() const override { return local_->shape(); }
  int agents() const override { return local_->agents(); }
  std::vector<EpisodeRecords> Evaluate(const std::vector<EvaluationJob>& jobs) override;
  Environment* environment() override { return local_->environment(); }
  void Close() override;

  /// `islands`: the rank of every job of no one island (-1 for the others): contiguous
  /// blocks in job order, one per rank (speeds.size() ranks), sized in proportion to
  /// `speeds`, the ranks' episodes per second (equal blocks unless all are above 0).
  static std::vector<int> SharedOwners(const std::vector<EvaluationJob>& jobs,
                                       const std::vector<double>& speeds);
  /// Bytes sent between ranks by this wrapper so far (this rank's share), and messages.
  long long bytes_sent() const { return bytes_sent_; }
  long long messages_sent() const { return messages_sent_; }

 private:
  /// The outcome of job `j` as text: its records, or the error that stopped it.
  std::string EvaluateOne(const std::vector<EvaluationJob>& jobs, std::size_t j);
  std::vector<std::string> Farm(const std::vector<EvaluationJob>& jobs);
  /// Takes in what rank `rank` evaluated in the last batch (episodes, seconds).
  void UpdateSpeed(std::size_t rank, double episodes, double seconds);

  std::unique_ptr<Wrapper> local_;
  Mode mode_;
  int islands_;
  long long bytes_sent_ = 0;
  long long messages_sent_ = 0;
  long long batches_ = 0;
  long long episodes_ = 0;     ///< evaluated on this rank
  double evaluating_s_ = 0.0;  ///< in the local wrapper
  double wrapper_s_ = 0.0;     ///< in Evaluate, communication and waiting included
  std::vector<double> speed_;  ///< `islands`: every rank's episodes per second (0: unknown)
};

}  // namespace evorof
