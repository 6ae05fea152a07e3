#include "evorof/wrapper/external_wrapper.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "evorof/common/error.h"
#include "evorof/common/interrupt.h"
#include "evorof/common/log.h"
#include "evorof/common/options.h"
#include "evorof/common/utf8.h"

namespace evorof {
namespace {

constexpr std::size_t kMaxLine = 1 << 20;

// splits on spaces and tabs
std::vector<std::string> Tokens(const std::string& line) {
  std::vector<std::string> tokens;
  std::istringstream in(line);
  std::string token;
  while (in >> token) tokens.push_back(token);
  return tokens;
}

bool ParseNumber(const std::string& token, double& value) {
  const char* begin = token.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtod(begin, &end);
  return end != begin && *end == '\0' && errno != ERANGE && std::isfinite(value);
}

// inputs or outputs an environment may declare: an obs line of as many numbers stays within
// the 1 MiB line limit, and the minimal network (inputs x outputs links) within memory
constexpr long kMaxCount = 50000;
constexpr long kMaxLinks = 1000000;

bool ParseCount(const std::string& token, int& value) {
  const char* begin = token.c_str();
  char* end = nullptr;
  const long v = std::strtol(begin, &end, 10);
  if (end == begin || *end != '\0' || v < 0 || v > kMaxCount) return false;
  value = static_cast<int>(v);
  return true;
}

}  // namespace

std::string ParseEnvLine(const std::string& line, ControllerShape& shape) {
  const std::vector<std::string> tokens = Tokens(line);
  if (tokens.size() != 3 || tokens[0] != "env") return "expected 'env <n_inputs> <n_outputs>'";
  const std::string counts = " (0 <= n_inputs <= " + std::to_string(kMaxCount) +
                             ", 1 <= n_outputs <= " + std::to_string(kMaxCount) + ")";
  if (!ParseCount(tokens[1], shape.inputs))
    return "n_inputs '" + tokens[1] + "' is not a count" + counts;
  if (!ParseCount(tokens[2], shape.outputs) || shape.outputs < 1)
    return "n_outputs '" + tokens[2] + "' is not a count" + counts;
  if (static_cast<long long>(shape.inputs + 1) * shape.outputs > kMaxLinks)
    return "(n_inputs + 1) x n_outputs is more than " + std::to_string(kMaxLinks) +
           " (the links of the smallest network)";
  return "";
}

std::string ParseEpisodeLine(const std::string& line, std::vector<double>& inputs, bool& done,
                             double& fitness) {
  const std::vector<std::string> tokens = Tokens(line);
  if (tokens.empty()) return "empty line; expected 'obs ...' or 'done <fitness>'";
  if (tokens[0] == "obs") {
    done = false;
    if (tokens.size() != inputs.size() + 1)
      return "expected " + std::to_string(inputs.size()) + " values after 'obs', got " +
             std::to_string(tokens.size() - 1);
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      if (!ParseNumber(tokens[k + 1], inputs[k]))
        return "value " + std::to_string(k + 1) + " '" + tokens[k + 1] + "' is not a finite number";
    }
    return "";
  }
  if (tokens[0] == "done") {
    done = true;
    if (tokens.size() != 2 || !ParseNumber(tokens[1], fitness))
      return "expected 'done <fitness>' with one finite number";
    return "";
  }
  return "expected 'obs ...' or 'done <fitness>'";
}

ExternalWrapper::ExternalWrapper(ExternalSettings settings) : settings_(std::move(settings)) {
  // a worker that exits makes writes fail with EPIPE instead of killing us
  std::signal(SIGPIPE, SIG_IGN);
  workers_.resize(static_cast<std::size_t>(settings_.workers));
  try {
    for (Worker& worker : workers_) Start(worker);
    for (std::size_t i = 0; i < workers_.size(); ++i) {
      Worker& worker = workers_[i];
      worker.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(settings_.timeout_s));
      std::string line;
      while (!NextLine(worker, line)) {
        const auto left = worker.deadline - Clock::now();
        pollfd fd{worker.from_child, POLLIN, 0};
        const int ms = static_cast<int>(std::max<long long>(
            0, std::chrono::duration_cast<std::chrono::milliseconds>(left).count()));
        // (at least every 100 ms a look at whether the process ended)
        const int ready = ms == 0 ? 0 : poll(&fd, 1, std::min(ms, 100));
        if (ready == 0) {
          FailIfEnded(worker);
          if (Clock::now() < worker.deadline) continue;
          Fail(worker, "",
               "no 'env <n_inputs> <n_outputs>' line within " +
                   std::to_string(settings_.timeout_s) + " s");
        }
        if (ready < 0) continue;  // EINTR
        if (!Receive(worker)) FailExited(worker);
      }
      ControllerShape shape;
      if (const std::string error = ParseEnvLine(line, shape); !error.empty())
        Fail(worker, line, error);
      if (i == 0) {
        shape_ = shape;
        shape_.tick_s = settings_.tick_s;
      } else if (shape.inputs != shape_.inputs || shape.outputs != shape_.outputs) {
        Fail(worker, line,
             "workers disagree on the shape: worker 0 said env " + std::to_string(shape_.inputs) +
                 " " + std::to_string(shape_.outputs));
      }
    }
  } catch (...) {
    Shutdown(0.2);
    throw;
  }
  Logger("wrapper")->info("external: {} worker(s) of '{}', {} inputs, {} outputs",
                          settings_.workers, settings_.command, shape_.inputs, shape_.outputs);
}

ExternalWrapper::~ExternalWrapper() { Shutdown(1.0); }

void ExternalWrapper::Start(Worker& worker) {
  int to_child[2], from_child[2];
  if (pipe2(to_child, O_CLOEXEC) != 0) throw Error("external: cannot create a pipe");
  if (pipe2(from_child, O_CLOEXEC) != 0) {
    close(to_child[0]);
    close(to_child[1]);
    throw Error("external: cannot create a pipe");
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    for (int fd : {to_child[0], to_child[1], from_child[0], from_child[1]}) close(fd);
    throw Error(SourceLocation{settings_.command, 0, ""}, "external: cannot fork");
  }
  if (pid == 0) {
    // the child: its own process group (so that everything the command starts can be
    // ended together), the pipes as stdin and stdout, then the shell runs the command
    setpgid(0, 0);
    // the shell ends with evorof however evorof ends (kill -9 too); what it started sees its
    // input end (a second Ctrl-C ends the whole group: AddChildProcessGroup)
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    dup2(to_child[0], STDIN_FILENO);
    dup2(from_child[1], STDOUT_FILENO);
    execl("/bin/sh", "sh", "-c", settings_.command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(to_child[0]);
  close(from_child[1]);
  AddChildProcessGroup(pid);  // a second Ctrl-C ends the command's whole group
  worker.pid = pid;
  worker.to_child = to_child[1];
  worker.from_child = from_child[0];
}

void ExternalWrapper::Send(Worker& worker, const std::string& text) {
  std::size_t sent = 0;
  while (sent < text.size()) {
    const ssize_t n = write(worker.to_child, text.data() + sent, text.size() - sent);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) FailExited(worker);
    sent += static_cast<std::size_t>(n);
  }
}

bool ExternalWrapper::Receive(Worker& worker) {
  char chunk[4096];
  while (true) {
    const ssize_t n = read(worker.from_child, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    worker.buffer.append(chunk, static_cast<std::size_t>(n));
    if (worker.buffer.size() > kMaxLine && worker.buffer.find('\n') == std::string::npos)
      Fail(worker, worker.buffer, "line longer than 1 MiB");
    return true;
  }
}

bool ExternalWrapper::NextLine(Worker& worker, std::string& line) {
  const std::size_t end = worker.buffer.find('\n');
  if (end == std::string::npos) return false;
  line = worker.buffer.substr(0, end);
  worker.buffer.erase(0, end + 1);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  ++worker.line;
  // the protocol is UTF-8 text (docs/external-protocol.md)
  if (const std::size_t bad = FirstInvalidUtf8(line); bad != std::string::npos)
    Fail(worker, line, "invalid UTF-8 at byte " + std::to_string(bad + 1) + " of the line");
  return true;
}

void ExternalWrapper::Fail(const Worker& worker, const std::string& line,
                           const std::string& message) {
  const int index = static_cast<int>(&worker - workers_.data());
  std::string element = "worker " + std::to_string(index);
  if (!line.empty() || worker.line > 0)
    element += ": line '" + PrintableExcerpt(line) + "'";  // escaped
  throw Error(SourceLocation{"external command '" + settings_.command + "'", worker.line, element},
              message);
}

void ExternalWrapper::FailExited(Worker& worker) {
  const std::string status = WaitStatus(worker, 1.0);
  std::string last = worker.buffer;
  if (status == "still running")
    Fail(worker, last, "the process closed its output (stdout) and is still running");
  Fail(worker, last, "the process ended early (" + status + ")");
}

void ExternalWrapper::FailIfEnded(Worker& worker) {
  if (worker.pid <= 0) return;
  siginfo_t info{};
  if (waitid(P_PID, static_cast<id_t>(worker.pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0 ||
      info.si_pid != worker.pid)
    return;
  // not reaped yet, so its number is not reused: what it started in its group ends with it
  kill(-worker.pid, SIGKILL);
  int status = 0;
  waitpid(worker.pid, &status, 0);
  RemoveChildProcessGroup(worker.pid);
  worker.pid = -1;
  worker.ended = DescribeWaitStatus(status);
  Fail(worker, worker.buffer, "the process ended early (" + worker.ended + ")");
}

std::string ExternalWrapper::WaitStatus(Worker& worker, double seconds) {
  if (worker.pid <= 0) return worker.ended.empty() ? "already reaped" : worker.ended;
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(seconds));
  int status = 0;
  while (true) {
    const pid_t r = waitpid(worker.pid, &status, WNOHANG);
    if (r == worker.pid) break;
    if (r < 0) return "status unknown";
    if (Clock::now() >= until) return "still running";
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  RemoveChildProcessGroup(worker.pid);
  worker.pid = -1;
  worker.ended = DescribeWaitStatus(status);
  return worker.ended;
}

std::vector<EpisodeRecords> ExternalWrapper::Evaluate(const std::vector<EvaluationJob>& jobs) {
  // the protocol speaks for one agent
  for (const EvaluationJob& job : jobs)
    if (job.controllers.size() != 1 || !job.controllers[0])
      throw std::logic_error("external: an episode has exactly one controller");
  std::vector<EpisodeRecord> records(jobs.size());
  std::vector<bool> finished(jobs.size(), false);
  auto per_job = [&] {
    std::vector<EpisodeRecords> list;
    for (EpisodeRecord& r : records) list.push_back({std::move(r)});
    return list;
  };
  if (jobs.empty()) return {};
  const auto timeout = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(settings_.timeout_s));
  const auto episode_time = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(settings_.max_episode_s));
  std::size_t next = 0, done = 0;
  std::vector<double> outputs(static_cast<std::size_t>(shape_.outputs));
  std::vector<double> inputs(static_cast<std::size_t>(shape_.inputs));

  auto start_job = [&](Worker& worker) {
    if (next >= jobs.size()) return;
    worker.job = static_cast<int>(next++);
    worker.steps = 0;
    worker.brain = jobs[static_cast<std::size_t>(worker.job)].controllers[0]->MakeBrain();
    Send(worker, "reset " + std::to_string(jobs[static_cast<std::size_t>(worker.job)].seed) + "\n");
    worker.deadline = Clock::now() + timeout;
    worker.episode_deadline = Clock::now() + episode_time;
  };
  // an episode that never ends (an environment that answers every act, never done)
  auto episode_too_long = [&](const Worker& worker) {
    Fail(worker, "",
         "the episode did not end within " + OptionNumber(settings_.max_episode_s) +
             " s (environment.max_episode_s)");
  };
  // one protocol line from a busy worker
  auto handle = [&](Worker& worker, const std::string& line) {
    if (worker.job < 0) Fail(worker, line, "unexpected line between episodes");
    bool episode_done = false;
    double fitness = 0.0;
    if (const std::string error = ParseEpisodeLine(line, inputs, episode_done, fitness);
        !error.empty())
      Fail(worker, line, error);
    if (!episode_done) {
      if (worker.steps >= settings_.max_episode_steps)
        Fail(worker, line,
             "the episode did not end within " + std::to_string(settings_.max_episode_steps) +
                 " steps (environment.max_episode_steps)");
      if (Clock::now() > worker.episode_deadline) episode_too_long(worker);
      std::fill(outputs.begin(), outputs.end(), 0.0);
      worker.brain->Step(settings_.tick_s, inputs, outputs);
      std::string act = "act";
      char number[40];
      for (double y : outputs) {
        std::snprintf(number, sizeof number, " %.17g", std::isfinite(y) ? y : 0.0);
        act += number;
      }
      act += '\n';
      ++worker.steps;
      Send(worker, act);
      worker.deadline = Clock::now() + timeout;
    } else {
      EpisodeRecord& record = records[static_cast<std::size_t>(worker.job)];
      record.reported = fitness;
      record.steps = worker.steps;
      finished[static_cast<std::size_t>(worker.job)] = true;
      worker.job = -1;
      ++done;
      start_job(worker);
    }
  };

  try {
    for (Worker& worker : workers_) start_job(worker);
    std::vector<pollfd> fds;
    std::vector<Worker*> polled;
    while (done < jobs.size()) {
      fds.clear();
      polled.clear();
      auto earliest = Clock::time_point::max();
      for (Worker& worker : workers_) {
        if (worker.job < 0) continue;
        fds.push_back({worker.from_child, POLLIN, 0});
        polled.push_back(&worker);
        earliest = std::min(earliest, worker.deadline);
      }
      // (at least every 100 ms a look at the signals)
      const long long ms = std::max<long long>(
          0,
          std::chrono::duration_cast<std::chrono::milliseconds>(earliest - Clock::now()).count() +
              1);
      const int ready = poll(fds.data(), fds.size(), static_cast<int>(std::min(ms, 100LL)));
      if (ready < 0 && errno != EINTR) throw Error("external: poll failed");
      if (Interrupted()) {
        // Ctrl-C or SIGTERM: the episodes under way may never end; the run stops at its
        // last checkpoint (the workers get quit, then SIGKILL after 1 s)
        Shutdown(1.0);
        throw EvaluationInterrupted();
      }
      for (std::size_t k = 0; k < fds.size(); ++k) {
        Worker& worker = *polled[k];
        if (fds[k].revents == 0) {
          FailIfEnded(worker);
          if (Clock::now() > worker.deadline)
            Fail(worker, "", "no reply within " + std::to_string(settings_.timeout_s) + " s");
          if (Clock::now() > worker.episode_deadline) episode_too_long(worker);
          continue;
        }
        if (!Receive(worker)) FailExited(worker);
        std::string line;
        while (worker.job >= 0 && NextLine(worker, line)) handle(worker, line);
        if (worker.job < 0 && !worker.buffer.empty() && NextLine(worker, line))
          Fail(worker, line, "unexpected line between episodes");
      }
    }
  } catch (const Error& e) {
    Shutdown(0.2);
    std::vector<std::optional<EpisodeRecords>> done(jobs.size());
    for (std::size_t k = 0; k < jobs.size(); ++k)
      if (finished[k]) done[k] = EpisodeRecords{records[k]};
    throw EvaluationError(e, std::move(done));
  }
  return per_job();
}

void ExternalWrapper::Close() { Shutdown(1.0); }

void ExternalWrapper::Shutdown(double grace_s) {
  for (Worker& worker : workers_) {
    if (worker.to_child >= 0) {
      if (worker.pid > 0) {
        const char quit[] = "quit\n";
        [[maybe_unused]] ssize_t n = write(worker.to_child, quit, sizeof quit - 1);
      }
      close(worker.to_child);
      worker.to_child = -1;
    }
  }
  // one grace period for all workers together
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(grace_s));
  for (Worker& worker : workers_) {
    const double left = std::max(0.0, std::chrono::duration<double>(until - Clock::now()).count());
    if (worker.pid > 0 && WaitStatus(worker, left) == "still running") {
      // the worker's whole process group: the shell and what it started
      kill(-worker.pid, SIGKILL);
      kill(worker.pid, SIGKILL);
      waitpid(worker.pid, nullptr, 0);
      RemoveChildProcessGroup(worker.pid);
      worker.pid = -1;
    }
    if (worker.from_child >= 0) {
      close(worker.from_child);
      worker.from_child = -1;
    }
  }
}

}  // namespace evorof
