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
       << r.damping_sum << ' ' << r.reported << ' ' << r.errors.size();
  for (double e : r.errors) line << ' ' << e;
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
  in >> tag >> r.steps >> r.max_steps >> success;
  r.success = success != 0;
  r.damping_sum = number();
  r.reported = number();
  in >> errors;
  if (!in || tag != "rec") throw Error(SourceLocation{"worker", 0, ""}, "bad record line");
  for (std::size_t k = 0; k < errors; ++k) r.errors.push_back(number());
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
  // job: "<seed> <bytes>\n<genome text>"; reply: one record line or "err <message>"
  std::string header, text;
  while (ReadLine(in, header)) {
    unsigned long long seed = 0;
    std::size_t bytes = 0;
    if (std::sscanf(header.c_str(), "%llu %zu", &seed, &bytes) != 2) break;
    if (!ReadExactly(in, text, bytes)) break;
    std::string reply;
    try {
      std::unique_ptr<Evolvable> controller = load_(text, "worker genome");
      reply = EncodeRecord(environment_->RunEpisode(*controller, seed));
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

std::vector<EpisodeRecord> ParallelPlainWrapper::Evaluate(const std::vector<EvaluationJob>& jobs) {
  std::vector<EpisodeRecord> records(jobs.size());
  std::vector<bool> finished(jobs.size(), false);
  std::size_t next = 0, done = 0;
  auto fail = [&](const std::string& message) {
    std::vector<std::optional<EpisodeRecord>> kept(jobs.size());
    for (std::size_t k = 0; k < jobs.size(); ++k)
      if (finished[k]) kept[k] = records[k];
    throw EvaluationError(Error(SourceLocation{description(), 0, ""}, message), std::move(kept));
  };
  auto start = [&](Worker& worker) {
    if (next >= jobs.size()) return;
    worker.job = static_cast<int>(next++);
    const EvaluationJob& job = jobs[static_cast<std::size_t>(worker.job)];
    const std::string text = job.controller->Serialize();
    std::ostringstream message;
    message << job.seed << ' ' << text.size() << '\n' << text;
    if (!WriteAll(worker.to_child, message.str())) fail("a worker process ended early");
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
      if (n <= 0) fail("a worker process ended early");
      worker.buffer.append(chunk, static_cast<std::size_t>(n));
      const std::size_t end = worker.buffer.find('\n');
      if (end == std::string::npos) continue;
      const std::string line = worker.buffer.substr(0, end);
      worker.buffer.erase(0, end + 1);
      if (line.rfind("err ", 0) == 0) fail(line.substr(4));
      const std::size_t job = static_cast<std::size_t>(worker.job);
      records[job] = DecodeRecord(line);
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
      kill(worker.pid, SIGTERM);
      waitpid(worker.pid, nullptr, 0);
      worker.pid = -1;
    }
    if (worker.from_child >= 0) close(worker.from_child);
    worker.from_child = -1;
  }
}

}  // namespace evorof
