#pragma once
// An in-process environment evaluated by forked worker processes.
//
// The workers are forked once, after the environment is made, so each owns a
// copy of it (and of any simulator state: ODE's globals are per process). For
// each episode the engine sends every agent's genome text and the episode
// seed; the worker restores the controllers, runs the episode and sends the
// records back. Results depend only on the genome and the seed, never on
// the worker: a saved genome evaluates bit-identically after loading
// (docs/genome-format.md).

#include <sys/types.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "evorof/wrapper/wrapper.h"

namespace evorof {

/// Restores a controller from its Serialize() text (ControllerFactory::Load).
using ControllerLoadFunction =
    std::function<std::unique_ptr<Evolvable>(const std::string& text, const std::string& source)>;

class ParallelPlainWrapper : public Wrapper {
 public:
  /// Forks `workers` processes sharing nothing but a pipe pair each.
  ParallelPlainWrapper(std::unique_ptr<Environment> environment, int workers,
                       ControllerLoadFunction load);
  ~ParallelPlainWrapper() override;

  std::string description() const override {
    return "plain:" + environment_->type() + " (" + std::to_string(workers_.size()) + " processes)";
  }
  ControllerShape shape() const override { return environment_->shape(); }
  int agents() const override { return environment_->agents(); }
  std::vector<EpisodeRecords> Evaluate(const std::vector<EvaluationJob>& jobs) override;
  Environment* environment() override { return environment_.get(); }
  void Close() override;

  /// The record as one text line and back (17 significant digits: exact).
  static std::string EncodeRecord(const EpisodeRecord& record);
  static EpisodeRecord DecodeRecord(const std::string& line);

 private:
  struct Worker {
    pid_t pid = -1;
    int to_child = -1;
    int from_child = -1;
    std::string buffer;
    int job = -1;
  };
  [[noreturn]] void WorkerLoop(int in, int out);

  std::unique_ptr<Environment> environment_;
  ControllerLoadFunction load_;
  std::vector<Worker> workers_;
};

}  // namespace evorof
