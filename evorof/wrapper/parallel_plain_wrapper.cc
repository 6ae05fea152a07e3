#include "evorof/wrapper/parallel_plain_wrapper.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "evorof/common/error.h"
#include "evorof/common/files.h"
#include "evorof/common/interrupt.h"

namespace evorof {
namespace {

bool WriteAll(int fd, const std::string& text) {
  std::size_t sent = 0;
  while (sent < text.size()) {
    const ssize_t n = write(fd, text.data() + sent, text.size() - sent);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

// reads exactly `size` bytes; false at end of file
bool ReadExactly(int fd, std::string& data, std::size_t size) {
  data.resize(size);
  std::size_t got = 0;
  while (got < size) {
    const ssize_t n = read(fd, data.data() + got, size - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    got += static_cast<std::size_t>(n);
  }
  return true;
}

// reads up to and including '\n' one byte at a time (short header lines only)
bool ReadLine(int fd, std::string& line) {
  line.clear();
  char c;
  while (true) {
    const ssize_t n = read(fd, &c, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    if (c == '\n') return true;
    line.push_back(c);
  }
}

}  // namespace

std::string ParallelPlainWrapper::EncodeRecord(const EpisodeRecord& r) {
  std::ostringstream line;
  line.precision(17);
  line << "rec " << r.steps << ' ' << r.max_steps << ' ' << (r.success ? 1 : 0) << ' '
       << (r.took_part ? 1 : 0) << ' ' << r.damping_sum << ' ' << r.reported << ' '
       << r.errors.size();
  for (double e : r.errors) line << ' ' << e;
  line << ' ' << r.metrics.size();
  for (const Metric& m : r.metrics) line << ' ' << m.name << ' ' << m.value;
  line << '\n';
  return line.str();
}

EpisodeRecord ParallelPlainWrapper::DecodeRecord(const std::string& line) {
  std::istringstream in(line);
  std::string tag;
  EpisodeRecord r;
  int success = 0;
  std::size_t errors = 0;
  // strtod reads what %.17g wrote exactly, including inf and nan
  auto number = [&in]() {
    std::string token;
    in >> token;
    return std::strtod(token.c_str(), nullptr);
  };
  int took_part = 1;
  in >> tag >> r.steps >> r.max_steps >> success >> took_part;
  r.success = success != 0;
  r.took_part = took_part != 0;
  r.damping_sum = number();
  r.reported = number();
  in >> errors;
  if (!in || tag != "rec") throw Error(SourceLocation{"worker", 0, ""}, "bad record line");
  for (std::size_t k = 0; k < errors; ++k) r.errors.push_back(number());
  std::size_t metrics = 0;
  in >> metrics;
  for (std::size_t k = 0; k < metrics && in; ++k) {
    Metric m;
    in >> m.name;
    m.value = number();
    r.metrics.push_back(std::move(m));
  }
  if (!in) throw Error(SourceLocation{"worker", 0, ""}, "bad record line");
  return r;
}

ParallelPlainWrapper::ParallelPlainWrapper(std::unique_ptr<Environment> environment, int workers,
                                           ControllerLoadFunction load)
    : environment_(std::move(environment)), load_(std::move(load)) {
  std::signal(SIGPIPE, SIG_IGN);
  std::fflush(nullptr);
  workers_.resize(static_cast<std::size_t>(workers));
  for (Worker& worker : workers_) {
    int to_child[2], from_child[2];
    if (pipe2(to_child, O_CLOEXEC) != 0 || pipe2(from_child, O_CLOEXEC) != 0) {
      Close();
      throw Error("plain: cannot create a pipe for a worker process");
    }
    const pid_t pid = fork();
    if (pid < 0) {
      Close();
      throw Error("plain: cannot fork a worker process");
    }
    if (pid == 0) {
      // a Ctrl-C reaches the whole process group: the worker finishes its episode silently
      SilenceInterruptMessage();
      // the run directory's lock stays the parent's alone (a killed run frees it at once)
      DirectoryLock::ReleaseInheritedLocks();
      close(to_child[1]);
      close(from_child[0]);
      // the pipes of the workers forked before belong to the parent
      for (Worker& other : workers_) {
        if (&other == &worker) break;
        close(other.to_child);
        close(other.from_child);
      }
      WorkerLoop(to_child[0], from_child[1]);
    }
    close(to_child[0]);
    close(from_child[1]);
    worker.pid = pid;
    worker.to_child = to_child[1];
    worker.from_child = from_child[0];
  }
}

ParallelPlainWrapper::~ParallelPlainWrapper() { Close(); }

void ParallelPlainWrapper::WorkerLoop(int in, int out) {
  // job: "<seed> <agents>\n", then per agent "<bytes>\n<genome text>" (bytes -1: no
  // controller); reply: "ok <agents>\n" and one record line per agent, or "err <message>"
  std::string header, text;
  while (ReadLine(in, header)) {
    unsigned long long seed = 0;
    std::size_t agents = 0;
    if (std::sscanf(header.c_str(), "%llu %zu", &seed, &agents) != 2) break;
    std::vector<std::string> texts(agents);
    std::vector<bool> present(agents, false);
    bool read = true;
    for (std::size_t a = 0; a < agents && read; ++a) {
      long long bytes = 0;
      read = ReadLine(in, header) && std::sscanf(header.c_str(), "%lld", &bytes) == 1;
      if (read && bytes >= 0) {
        read = ReadExactly(in, texts[a], static_cast<std::size_t>(bytes));
        present[a] = true;
      }
    }
    if (!read) break;
    std::string reply;
    try {
      std::vector<std::unique_ptr<Evolvable>> controllers(agents);
      std::vector<Evolvable*> pointers(agents, nullptr);
      for (std::size_t a = 0; a < agents; ++a) {
        if (!present[a]) continue;
        controllers[a] = load_(texts[a], "worker genome");
        pointers[a] = controllers[a].get();
      }
      const EpisodeRecords records = environment_->RunEpisode(pointers, seed);
      reply = "ok " + std::to_string(records.size()) + "\n";
      for (const EpisodeRecord& r : records) reply += EncodeRecord(r);
    } catch (const std::exception& e) {
      std::string message = e.what();
      for (char& c : message)
        if (c == '\n') c = ' ';
      reply = "err " + message + "\n";
    }
    if (!WriteAll(out, reply)) break;
  }
  _exit(0);
}

std::vector<EpisodeRecords> ParallelPlainWrapper::Evaluate(const std::vector<EvaluationJob>& jobs) {
  std::vector<EpisodeRecords> records(jobs.size());
  std::vector<bool> finished(jobs.size(), false);
  std::size_t next = 0, done = 0;
  auto fail = [&](const std::string& message, int exit_code = kExitBadInput) {
    std::vector<std::optional<EpisodeRecords>> kept(jobs.size());
    for (std::size_t k = 0; k < jobs.size(); ++k)
      if (finished[k]) kept[k] = records[k];
    throw EvaluationError(Error(SourceLocation{description(), 0, ""}, message, exit_code),
                          std::move(kept));
  };
  // a worker gone (killed by a signal, the OOM killer, a crash): no fault of the input, so
  // exit code 1, naming how it ended
  auto ended = [&](Worker& worker) {
    int status = 0;
    pid_t reaped = 0;
    for (int k = 0; k < 200 && (reaped = waitpid(worker.pid, &status, WNOHANG)) == 0; ++k)
      usleep(5000);
    const std::string how = reaped == worker.pid ? DescribeWaitStatus(status) : "still running";
    if (reaped == worker.pid) worker.pid = -1;
    fail("worker process " + std::to_string(&worker - workers_.data()) + " ended early (" + how +
             ")",
         kExitInternal);
  };
  auto start = [&](Worker& worker) {
    if (next >= jobs.size()) return;
    worker.job = static_cast<int>(next++);
    const EvaluationJob& job = jobs[static_cast<std::size_t>(worker.job)];
    std::ostringstream message;
    message << job.seed << ' ' << job.controllers.size() << '\n';
    for (const Evolvable* controller : job.controllers) {
      if (!controller) {
        message << "-1\n";
        continue;
      }
      const std::string text = controller->Serialize();
      message << text.size() << '\n' << text;
    }
    if (!WriteAll(worker.to_child, message.str())) ended(worker);
  };
  for (Worker& worker : workers_) start(worker);
  std::vector<pollfd> fds;
  std::vector<Worker*> polled;
  while (done < jobs.size()) {
    fds.clear();
    polled.clear();
    for (Worker& worker : workers_) {
      if (worker.job < 0) continue;
      fds.push_back({worker.from_child, POLLIN, 0});
      polled.push_back(&worker);
    }
    if (poll(fds.data(), fds.size(), -1) < 0 && errno != EINTR) fail("poll failed");
    for (std::size_t k = 0; k < fds.size(); ++k) {
      if (fds[k].revents == 0) continue;
      Worker& worker = *polled[k];
      char chunk[4096];
      const ssize_t n = read(worker.from_child, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) ended(worker);
      worker.buffer.append(chunk, static_cast<std::size_t>(n));
      const std::size_t end = worker.buffer.find('\n');
      if (end == std::string::npos) continue;
      const std::string line = worker.buffer.substr(0, end);
      if (line.rfind("err ", 0) == 0) fail(line.substr(4));
      std::size_t agents = 0;
      if (std::sscanf(line.c_str(), "ok %zu", &agents) != 1) fail("bad reply from a worker");
      // the reply is complete when every agent's record line has arrived
      std::vector<std::string> lines;
      std::size_t at = end + 1;
      while (lines.size() < agents) {
        const std::size_t stop = worker.buffer.find('\n', at);
        if (stop == std::string::npos) break;
        lines.push_back(worker.buffer.substr(at, stop - at));
        at = stop + 1;
      }
      if (lines.size() < agents) continue;
      worker.buffer.erase(0, at);
      const std::size_t job = static_cast<std::size_t>(worker.job);
      for (const std::string& record : lines) records[job].push_back(DecodeRecord(record));
      finished[job] = true;
      ++done;
      worker.job = -1;
      start(worker);
    }
  }
  return records;
}

void ParallelPlainWrapper::Close() {
  for (Worker& worker : workers_) {
    if (worker.to_child >= 0) close(worker.to_child);
    worker.to_child = -1;
  }
  for (Worker& worker : workers_) {
    if (worker.pid > 0) {
      // the worker exits at the end of its input; an episode in progress is cut short
      kill(worker.pid, SIGKILL);
      waitpid(worker.pid, nullptr, 0);
      worker.pid = -1;
    }
    if (worker.from_child >= 0) close(worker.from_child);
    worker.from_child = -1;
  }
}

}  // namespace evorof
