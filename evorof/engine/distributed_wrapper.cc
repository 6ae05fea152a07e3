#include "evorof/engine/distributed_wrapper.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <stdexcept>

#include "evorof/common/log.h"
#include "evorof/engine/distributed.h"
#include "evorof/engine/engine.h"
#include "evorof/genome/text_format.h"
#include "evorof/wrapper/parallel_plain_wrapper.h"

namespace evorof {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr int kTagJob = 101;
constexpr int kTagResult = 102;
// `evaluations`: rank 0 evaluates episodes itself between answers up to this many ranks
constexpr int kMasterEvaluatesUpTo = 4;

// "ok N\n" and N record lines
std::string EncodeRecords(const EpisodeRecords& records) {
  std::string text = "ok " + std::to_string(records.size()) + "\n";
  for (const EpisodeRecord& r : records) text.append(ParallelPlainWrapper::EncodeRecord(r));
  return text;
}

std::string EncodeError(const std::string& what) {
  std::string text = "err ";
  for (char c : what) text.push_back(c == '\n' ? ' ' : c);
  text.push_back('\n');
  return text;
}

const std::string kSkipped = "skip\n";

std::string NextLine(const std::string& text, std::size_t& at) {
  const std::size_t end = text.find('\n', at);
  if (end == std::string::npos) throw std::runtime_error("distributed: a truncated message");
  std::string line = text.substr(at, end - at);
  at = end + 1;
  return line;
}

// "<job> <bytes>\n<outcome>" per job, concatenated
std::string Frame(std::size_t job, const std::string& outcome) {
  std::string text = std::to_string(job);
  text.append(" ").append(std::to_string(outcome.size())).append("\n").append(outcome);
  return text;
}

void Unframe(const std::string& text, std::vector<std::string>& outcomes) {
  std::size_t at = 0;
  while (at < text.size()) {
    const std::string head = NextLine(text, at);
    char* end = nullptr;
    const unsigned long long job = std::strtoull(head.c_str(), &end, 10);
    const unsigned long long bytes = std::strtoull(end, nullptr, 10);
    if (job >= outcomes.size() || at + bytes > text.size())
      throw std::runtime_error("distributed: a malformed message");
    outcomes[job] = text.substr(at, bytes);
    at += bytes;
  }
}

// the outcomes of every job into records; the first error (in job order) is thrown as an
// EvaluationError with the records of every job that finished
std::vector<EpisodeRecords> Decode(const std::vector<std::string>& outcomes) {
  std::vector<std::optional<EpisodeRecords>> finished(outcomes.size());
  std::optional<std::string> error;
  for (std::size_t j = 0; j < outcomes.size(); ++j) {
    const std::string& text = outcomes[j];
    std::size_t at = 0;
    const std::string head = NextLine(text, at);
    if (head.rfind("ok ", 0) == 0) {
      const std::size_t n = std::strtoull(head.c_str() + 3, nullptr, 10);
      EpisodeRecords records;
      for (std::size_t a = 0; a < n; ++a)
        records.push_back(ParallelPlainWrapper::DecodeRecord(NextLine(text, at) + "\n"));
      finished[j] = std::move(records);
    } else if (head.rfind("err ", 0) == 0) {
      if (!error) error = head.substr(4);
    } else if (head != "skip") {
      throw std::runtime_error("distributed: a malformed outcome '" + head + "'");
    }
  }
  if (!error) {
    for (const auto& f : finished)
      if (!f) throw std::runtime_error("distributed: an episode nobody evaluated");
    std::vector<EpisodeRecords> records;
    for (auto& f : finished) records.push_back(std::move(*f));
    return records;
  }
  // every rank throws this alike: the error is the run's, not one process's
  distributed::SetErrorsCollective(true);
  throw EvaluationError(Error(*error), std::move(finished));
}

}  // namespace

DistributedWrapper::DistributedWrapper(std::unique_ptr<Wrapper> local, Mode mode, int islands)
    : local_(std::move(local)), mode_(mode), islands_(islands) {}

std::string DistributedWrapper::description() const {
  return local_->description() + " over " + std::to_string(distributed::Size()) + " ranks (" +
         (mode_ == Mode::kIslands ? "islands" : "evaluations") + ")";
}

std::string DistributedWrapper::EvaluateOne(const std::vector<EvaluationJob>& jobs, std::size_t j) {
  const double start = Now();
  ++episodes_;
  try {
    const std::vector<EpisodeRecords> records = local_->Evaluate({jobs[j]});
    evaluating_s_ += Now() - start;
    return EncodeRecords(records.at(0));
  } catch (const EvaluationError& e) {
    evaluating_s_ += Now() - start;
    return EncodeError(e.what());
  }
}

std::vector<std::string> DistributedWrapper::Farm(const std::vector<EvaluationJob>& jobs) {
  const int ranks = distributed::Size();
  std::vector<std::string> outcomes(jobs.size(), kSkipped);
  if (distributed::Rank() != 0) {
    // a worker: episodes from rank 0 until it says the batch is done
    while (true) {
      int from = 0;
      const long long j = std::atoll(distributed::Receive(kTagJob, from).c_str());
      if (j < 0) break;
      std::string reply =
          Frame(static_cast<std::size_t>(j), EvaluateOne(jobs, static_cast<std::size_t>(j)));
      bytes_sent_ += static_cast<long long>(reply.size());
      ++messages_sent_;
      // posted: rank 0 takes it between its own episodes, this rank goes on with the next
      distributed::Post(0, kTagResult, std::move(reply));
    }
    distributed::CompletePosts();
  } else {
    std::size_t next = 0, sent = 0, received = 0;
    bool failed = false;
    auto hand_out = [&](int to) {
      distributed::Post(to, kTagJob, std::to_string(next++));
      ++sent;
      ++messages_sent_;
    };
    auto take = [&] {
      int from = 0;
      const std::string reply = distributed::Receive(kTagResult, from);
      std::vector<std::string> one(jobs.size());
      Unframe(reply, one);
      for (std::size_t j = 0; j < one.size(); ++j) {
        if (one[j].empty()) continue;
        outcomes[j] = one[j];
        failed = failed || one[j].rfind("err ", 0) == 0;
      }
      ++received;
      if (next < jobs.size() && !failed) hand_out(from);
    };
    // two episodes in hand per worker: it need not wait while rank 0 evaluates one of its
    // own, which rank 0 does only up to kMasterEvaluatesUpTo ranks (beyond, answering the
    // others is its work)
    const bool master_evaluates = ranks <= kMasterEvaluatesUpTo;
    for (int w = 1; w < ranks; ++w)
      for (int k = 0; k < 2 && next < jobs.size(); ++k) hand_out(w);
    while (received < sent || (master_evaluates && next < jobs.size() && !failed)) {
      while (received < sent && distributed::Waiting(kTagResult)) take();
      if (master_evaluates && next < jobs.size() && !failed) {
        const std::size_t j = next++;
        outcomes[j] = EvaluateOne(jobs, j);
        failed = failed || outcomes[j].rfind("err ", 0) == 0;
      } else if (received < sent) {
        take();
      }
    }
    for (int w = 1; w < ranks; ++w) {
      distributed::Post(w, kTagJob, "-1");
      ++messages_sent_;
    }
    distributed::CompletePosts();
  }
  // every rank gets every record
  std::string all;
  if (distributed::Rank() == 0)
    for (std::size_t j = 0; j < outcomes.size(); ++j) all.append(Frame(j, outcomes[j]));
  all = distributed::Broadcast(all);
  if (distributed::Rank() == 0) {
    bytes_sent_ += static_cast<long long>(all.size());
    ++messages_sent_;
  }
  Unframe(all, outcomes);
  return outcomes;
}

std::vector<int> DistributedWrapper::SharedOwners(const std::vector<EvaluationJob>& jobs,
                                                  const std::vector<double>& speeds) {
  // the jobs of no one island, numbered in job order, cut into one block per rank: rank r's
  // block in proportion to its speed (equal until every rank has been measured)
  const int ranks = static_cast<int>(speeds.size());
  if (ranks < 1) throw std::logic_error("DistributedWrapper::SharedOwners: no ranks");
  std::size_t shared = 0;
  for (const EvaluationJob& job : jobs) shared += job.island < 0 ? 1 : 0;
  std::vector<double> weight(speeds.size(), 1.0);
  if (std::all_of(speeds.begin(), speeds.end(), [](double v) { return v > 0 && std::isfinite(v); }))
    weight = speeds;
  double total = 0.0;
  for (double w : weight) total += w;
  std::vector<std::size_t> end(static_cast<std::size_t>(ranks));
  double sum = 0.0;
  for (int r = 0; r < ranks; ++r) {
    sum += weight[static_cast<std::size_t>(r)];
    end[static_cast<std::size_t>(r)] =
        r + 1 == ranks
            ? shared
            : static_cast<std::size_t>(std::llround(static_cast<double>(shared) * sum / total));
  }
  std::vector<int> owners(jobs.size(), -1);
  std::size_t m = 0;
  int r = 0;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (jobs[j].island >= 0) continue;
    while (r + 1 < ranks && m >= end[static_cast<std::size_t>(r)]) ++r;
    owners[j] = r;
    ++m;
  }
  return owners;
}

void DistributedWrapper::UpdateSpeed(std::size_t rank, double episodes, double seconds) {
  if (rank >= speed_.size() || !(episodes > 0) || !(seconds > 0) || !std::isfinite(seconds)) return;
  // episodes per second, smoothed over the batches
  double& v = speed_[rank];
  const double now = episodes / seconds;
  v = v > 0 ? 0.5 * (v + now) : now;
}

void DistributedWrapper::Close() {
  Logger("wrapper")->info(
      "{}: {} batches, {} episodes evaluated here in {:.6f} s, {:.6f} s in the wrapper in all; "
      "{} messages, {} bytes sent by this rank",
      distributed::Describe(), batches_, episodes_, evaluating_s_, wrapper_s_, messages_sent_,
      bytes_sent_);
  local_->Close();
}

std::vector<EpisodeRecords> DistributedWrapper::Evaluate(const std::vector<EvaluationJob>& jobs) {
  const double start = Now();
  struct Account {  // the time in this call, also when it throws
    double start;
    double& total;
    ~Account() { total += Now() - start; }
  } account{start, wrapper_s_};
  const int ranks = distributed::Size(), rank = distributed::Rank();
  ++batches_;
  if (mode_ == Mode::kEvaluations) return Decode(Farm(jobs));
  // islands: this rank's episodes, in job order, in one batch (its own workers share them);
  // episodes of no one island (several agents) in blocks sized to the ranks' speeds
  if (static_cast<int>(speed_.size()) != ranks) speed_.assign(static_cast<std::size_t>(ranks), 0.0);
  const std::vector<int> owners = SharedOwners(jobs, speed_);
  std::vector<std::size_t> mine;
  std::vector<EvaluationJob> own;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const int owner =
        jobs[j].island >= 0 ? IslandOwner(jobs[j].island, islands_, ranks) : owners[j];
    if (owner != rank) continue;
    mine.push_back(j);
    own.push_back(jobs[j]);
  }
  std::string text;
  const double evaluating_before = evaluating_s_;
  if (!own.empty()) {
    const double evaluation_start = Now();
    episodes_ += static_cast<long long>(own.size());
    struct Evaluating {
      double start;
      double& total;
      ~Evaluating() { total += Now() - start; }
    } evaluating{evaluation_start, evaluating_s_};
    try {
      const std::vector<EpisodeRecords> records = local_->Evaluate(own);
      for (std::size_t k = 0; k < mine.size(); ++k)
        text.append(Frame(mine[k], EncodeRecords(records.at(k))));
    } catch (const EvaluationError& e) {
      // the first episode without a record failed; the later ones may not have run
      bool reported = false;
      for (std::size_t k = 0; k < mine.size(); ++k) {
        const auto& f = e.finished().size() > k ? e.finished()[k] : std::nullopt;
        if (f) {
          text.append(Frame(mine[k], EncodeRecords(*f)));
        } else {
          text.append(Frame(mine[k], reported ? kSkipped : EncodeError(e.what())));
          reported = true;
        }
      }
    }
  }
  // first line: this rank's episodes and their time, for the next batch's shares
  text.insert(
      0, std::to_string(own.size()) + ' ' + FormatExact(evaluating_s_ - evaluating_before) + '\n');
  const std::vector<std::string> parts = distributed::AllGather(text);
  bytes_sent_ += static_cast<long long>(text.size());
  ++messages_sent_;
  std::vector<std::string> outcomes(jobs.size(), kSkipped);
  for (std::size_t r = 0; r < parts.size(); ++r) {
    std::size_t at = 0;
    const std::string head = NextLine(parts[r], at);
    char* end = nullptr;
    const double episodes = std::strtod(head.c_str(), &end);
    const double seconds = std::strtod(end, nullptr);
    UpdateSpeed(r, episodes, seconds);
    Unframe(parts[r].substr(at), outcomes);
  }
  return Decode(outcomes);
}

}  // namespace evorof
