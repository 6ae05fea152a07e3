#pragma once
// Wrapper: the engine's interface to where controllers are evaluated.
//
// The engine hands a batch of episodes (the controllers of every agent + the
// episode seed) to the wrapper and gets the records of each back (one per
// agent), in the same order. The plain wrapper runs an in-process Environment;
// the parallel plain wrapper runs it in forked workers; the external wrapper
// drives child processes over a line protocol (docs/external-protocol.md),
// several in parallel. Results never depend on how many workers there are.

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "evorof/common/error.h"
#include "evorof/control/evolvable.h"
#include "evorof/wrapper/environment.h"

namespace evorof {

/// One episode: the controller of every agent (null: the agent takes no
/// part) and the seed of the episode.
struct EvaluationJob {
  std::vector<Evolvable*> controllers;
  std::uint64_t seed = 0;
  /// the island the controller comes from (one agent), -1 for an episode of several islands
  /// (which ranks of an MPI job evaluate which episodes, docs/distributed.md)
  int island = -1;
};

/// Thrown by Wrapper::Evaluate when an evaluation failed: the error, and the
/// records of the jobs that had finished (null for the others), so that
/// nothing already measured is lost.
class EvaluationError : public Error {
 public:
  EvaluationError(const Error& error, std::vector<std::optional<EpisodeRecords>> finished)
      : Error(error), finished_(std::move(finished)) {}
  const std::vector<std::optional<EpisodeRecords>>& finished() const { return finished_; }

 private:
  std::vector<std::optional<EpisodeRecords>> finished_;
};

/// Thrown by Wrapper::Evaluate when Ctrl-C or SIGTERM (evorof/common/interrupt.h) ended the
/// batch before its episodes did (an external environment's episodes may never end): nothing
/// of the batch is kept, and the run stops at its last checkpoint.
class EvaluationInterrupted : public std::runtime_error {
 public:
  EvaluationInterrupted() : std::runtime_error("evaluations interrupted") {}
};

class Wrapper {
 public:
  virtual ~Wrapper() = default;

  /// "plain:xor", "external:./env.sh" -- for logs and errors.
  virtual std::string description() const = 0;
  /// Inputs and outputs of the controllers this wrapper evaluates.
  virtual ControllerShape shape() const = 0;
  /// Agents per episode.
  virtual int agents() const { return 1; }
  /// Runs every job; the i-th records belong to the i-th job, one per agent.
  /// Failures throw EvaluationError.
  virtual std::vector<EpisodeRecords> Evaluate(const std::vector<EvaluationJob>& jobs) = 0;
  /// The in-process environment, when there is one (success criterion,
  /// champion test, default fitness); null for external environments.
  virtual Environment* environment() { return nullptr; }
  /// Ends the workers; called once at the end of a run (also after errors).
  virtual void Close() {}
};

/// Runs an in-process environment, one episode after the other.
class PlainWrapper : public Wrapper {
 public:
  explicit PlainWrapper(std::unique_ptr<Environment> environment)
      : environment_(std::move(environment)) {}

  std::string description() const override { return "plain:" + environment_->type(); }
  ControllerShape shape() const override { return environment_->shape(); }
  int agents() const override { return environment_->agents(); }
  std::vector<EpisodeRecords> Evaluate(const std::vector<EvaluationJob>& jobs) override {
    std::vector<EpisodeRecords> records;
    records.reserve(jobs.size());
    for (const EvaluationJob& job : jobs) {
      try {
        records.push_back(environment_->RunEpisode(job.controllers, job.seed));
      } catch (const Error& e) {
        std::vector<std::optional<EpisodeRecords>> finished(records.begin(), records.end());
        finished.resize(jobs.size());
        throw EvaluationError(e, std::move(finished));
      }
    }
    return records;
  }
  Environment* environment() override { return environment_.get(); }

 private:
  std::unique_ptr<Environment> environment_;
};

}  // namespace evorof
