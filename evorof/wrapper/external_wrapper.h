#pragma once
// The external wrapper: environments in child processes, driven over a line
// protocol on their stdin/stdout (docs/external-protocol.md).
//
//   env -> engine, once at start:  env <n_inputs> <n_outputs>
//   engine -> env:                 reset <seed>
//   env -> engine:                 obs <x1> ... <xn>
//   engine -> env:                 act <y1> ... <ym>
//   env -> engine:                 obs ... (next step)  or  done <fitness>
//   engine -> env, at the end:     quit
//
// An episode ends within max_episode_steps steps and max_episode_s seconds, or the run stops
// with an error naming the environment. Ctrl-C or SIGTERM abandons the episodes under way
// (EvaluationInterrupted): the workers get `quit` and are killed after 1 s.
//
// `workers` copies of the command run at the same time, each running one
// episode after the other; the engine steps the controllers in one thread as
// the observations arrive. A protocol violation throws evorof::Error naming
// the command, the worker and the offending line.

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

#include "evorof/wrapper/wrapper.h"

namespace evorof {

struct ExternalSettings {
  std::string command;      ///< run through /bin/sh -c
  int workers = 1;          ///< processes in parallel
  double timeout_s = 10.0;  ///< longest wait for any reply [s]
  double tick_s = 0.0;  ///< the environment's control tick handed to the brains [s] (0: untimed)
  /// the most `obs` lines of one episode; a longer episode is a failure of the environment
  long long max_episode_steps = 10000000;
  /// the longest wall time of one episode [s]; a longer episode is a failure of the environment
  double max_episode_s = 3600.0;
};

/// Reads the `env <n_inputs> <n_outputs>` line into `shape` (inputs and outputs). Returns
/// what is wrong with the line, or "" when it is valid.
std::string ParseEnvLine(const std::string& line, ControllerShape& shape);

/// Reads a line of an episode: `obs <x1> ... <xn>` with n = inputs.size() finite numbers
/// (into `inputs`, done = false) or `done <fitness>` (done = true). Returns what is wrong
/// with the line, or "" when it is valid.
std::string ParseEpisodeLine(const std::string& line, std::vector<double>& inputs, bool& done,
                             double& fitness);

class ExternalWrapper : public Wrapper {
 public:
  /// Starts the workers and reads their `env` lines. Throws evorof::Error
  /// when a worker does not start, says something else, or the workers
  /// disagree on the shape.
  explicit ExternalWrapper(ExternalSettings settings);
  ~ExternalWrapper() override;

  std::string description() const override { return "external:" + settings_.command; }
  ControllerShape shape() const override { return shape_; }
  std::vector<EpisodeRecords> Evaluate(const std::vector<EvaluationJob>& jobs) override;
  /// Sends quit, waits briefly for every worker to exit, kills the rest.
  void Close() override;

 private:
  using Clock = std::chrono::steady_clock;
  struct Worker {
    pid_t pid = -1;
    int to_child = -1;    ///< the child's stdin
    int from_child = -1;  ///< the child's stdout
    std::string buffer;   ///< bytes read, not yet a full line
    int line = 0;         ///< lines received so far
    int job = -1;         ///< the job it is running, -1 when idle
    long steps = 0;
    Clock::time_point deadline;          ///< of the next line (timeout_s)
    Clock::time_point episode_deadline;  ///< of the episode's end (max_episode_s)
    std::unique_ptr<Brain> brain;        ///< the running controller of its job
    std::string ended;                   ///< how it ended, once reaped (DescribeWaitStatus)
  };

  void Start(Worker& worker);
  void Send(Worker& worker, const std::string& text);
  /// Reads what is available; false at end of file.
  bool Receive(Worker& worker);
  /// Takes the next full line out of the buffer.
  bool NextLine(Worker& worker, std::string& line);
  [[noreturn]] void Fail(const Worker& worker, const std::string& line, const std::string& message);
  /// The worker's output (its stdout) reached its end: it ended, or closed it and runs on.
  [[noreturn]] void FailExited(Worker& worker);
  /// How the worker ended, waiting up to `seconds`: "exit status 3", or "still running".
  std::string WaitStatus(Worker& worker, double seconds);
  /// Fails at once when the worker has ended though its output is still open (what it started
  /// in the background holds it), instead of waiting for a line until the timeout.
  void FailIfEnded(Worker& worker);
  void Shutdown(double grace_s);

  ExternalSettings settings_;
  ControllerShape shape_;
  std::vector<Worker> workers_;
};

}  // namespace evorof
