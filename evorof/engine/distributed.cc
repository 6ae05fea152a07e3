#include "evorof/engine/distributed.h"

#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <deque>
#include <stdexcept>

#ifdef EVOROF_WITH_MPI
#include <mpi.h>
#endif

namespace evorof::distributed {
namespace {

[[maybe_unused]] bool joined = false;  // MPI_Init was called (MPI builds only)
int size = 1;
int rank = 0;
bool errors_collective = true;

#ifdef EVOROF_WITH_MPI
void Check(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(std::string("MPI ").append(what).append(": ").append(text, length));
}

int Count(std::size_t n) {
  if (n > 2147483647u) throw std::runtime_error("MPI: a message of more than 2 GiB");
  return static_cast<int>(n);
}

// Waits for `request` without holding a core: after 0.2 ms of polling it sleeps 0.1 ms
// between polls, so that a rank waiting for the others (for the batch's last episode, for
// rank 0's files) leaves the core to them when ranks share cores
void Pause(int& polls) {
  if (++polls < 200) return;
  const timespec pause{0, 100000};
  nanosleep(&pause, nullptr);
}

void Wait(MPI_Request& request, const char* what) {
  int done = 0, polls = 0;
  while (true) {
    Check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), what);
    if (done) return;
    Pause(polls);
  }
}
#endif

}  // namespace

bool Built() {
#ifdef EVOROF_WITH_MPI
  return true;
#else
  return false;
#endif
}

void Initialize(int* argc, char*** argv) {
#ifdef EVOROF_WITH_MPI
  const bool launched =
      std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE");
  if (!launched || std::getenv("EVOROF_NO_MPI")) return;
  int provided = 0;
  Check(MPI_Init_thread(argc, argv, MPI_THREAD_SINGLE, &provided), "init");
  joined = true;
  // errors come back as codes (and become exceptions) instead of ending the job silently
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  setenv("EVOROF_NO_MPI", "1", 1);
#else
  (void)argc;
  (void)argv;
  // several copies of a build without MPI would write one run directory at once
  const char* ranks = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (!ranks) ranks = std::getenv("PMI_SIZE");
  if (ranks && std::atoi(ranks) > 1 && !std::getenv("EVOROF_NO_MPI")) {
    std::fprintf(stderr,
                 "evorof: built without MPI (-DEVOROF_MPI=OFF): it cannot run as %s ranks of an "
                 "MPI job (docs/distributed.md)\n",
                 ranks);
    std::_Exit(2);
  }
#endif
}

bool Joined() { return joined; }

void Finalize() {
#ifdef EVOROF_WITH_MPI
  if (joined) MPI_Finalize();
  joined = false;
#endif
}

void Abort(int code) {
#ifdef EVOROF_WITH_MPI
  if (joined) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::_Exit(code);
}

int Size() { return size; }
int Rank() { return rank; }

std::string Describe() {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  return "rank " + std::to_string(rank) + " of " + std::to_string(size) + " on " + host + " (pid " +
         std::to_string(getpid()) + ")";
}

std::string Broadcast(const std::string& text, int root) {
#ifdef EVOROF_WITH_MPI
  if (!joined || size == 1) return text;
  long long n = static_cast<long long>(text.size());
  MPI_Request request;
  Check(MPI_Ibcast(&n, 1, MPI_LONG_LONG, root, MPI_COMM_WORLD, &request), "broadcast");
  Wait(request, "broadcast");
  std::string out = rank == root ? text : std::string(static_cast<std::size_t>(n), '\0');
  if (n > 0) {
    Check(MPI_Ibcast(out.data(), Count(out.size()), MPI_CHAR, root, MPI_COMM_WORLD, &request),
          "broadcast");
    Wait(request, "broadcast");
  }
  return out;
#else
  (void)root;
  return text;
#endif
}

namespace {

#ifdef EVOROF_WITH_MPI
// the texts of every rank (all: every rank gets them; else rank 0 only)
std::vector<std::string> Collect(const std::string& text, bool all) {
  const int n = Count(text.size());
  std::vector<int> counts(static_cast<std::size_t>(size)), offsets(counts.size());
  MPI_Request request;
  if (all)
    Check(MPI_Iallgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD, &request),
          "gather");
  else
    Check(MPI_Igather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD, &request),
          "gather");
  Wait(request, "gather");
  std::size_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    offsets[r] = Count(total);
    total += static_cast<std::size_t>(counts[r]);
  }
  std::string buffer(all || rank == 0 ? total : 0, '\0');
  if (all)
    Check(MPI_Iallgatherv(text.data(), n, MPI_CHAR, buffer.data(), counts.data(), offsets.data(),
                          MPI_CHAR, MPI_COMM_WORLD, &request),
          "gather");
  else
    Check(MPI_Igatherv(text.data(), n, MPI_CHAR, buffer.data(), counts.data(), offsets.data(),
                       MPI_CHAR, 0, MPI_COMM_WORLD, &request),
          "gather");
  Wait(request, "gather");
  std::vector<std::string> list;
  if (!all && rank != 0) return list;
  for (std::size_t r = 0; r < counts.size(); ++r)
    list.push_back(
        buffer.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(counts[r])));
  return list;
}
#endif

}  // namespace

std::vector<std::string> AllGather(const std::string& text) {
#ifdef EVOROF_WITH_MPI
  if (joined && size > 1) return Collect(text, true);
#endif
  return {text};
}

std::vector<std::string> Gather(const std::string& text) {
#ifdef EVOROF_WITH_MPI
  if (joined && size > 1) return Collect(text, false);
#endif
  return {text};
}

void Barrier() {
#ifdef EVOROF_WITH_MPI
  if (!joined || size == 1) return;
  MPI_Request request;
  Check(MPI_Ibarrier(MPI_COMM_WORLD, &request), "barrier");
  Wait(request, "barrier");
#endif
}

void Send(int to, int tag, const std::string& text) {
#ifdef EVOROF_WITH_MPI
  if (!joined) throw std::logic_error("distributed::Send without MPI");
  Check(MPI_Send(text.data(), Count(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD), "send");
#else
  (void)to;
  (void)tag;
  (void)text;
  throw std::logic_error("distributed::Send without MPI");
#endif
}

#ifdef EVOROF_WITH_MPI
namespace {
// posted sends in flight: each request with the text it sends (deque: the texts stay put)
struct Posted {
  MPI_Request request;
  std::string text;
};
std::deque<Posted> posted;

// drops the posted sends at the front that have been delivered
void DropDelivered() {
  while (!posted.empty()) {
    int done = 0;
    Check(MPI_Test(&posted.front().request, &done, MPI_STATUS_IGNORE), "send");
    if (!done) return;
    posted.pop_front();
  }
}
}  // namespace
#endif

void Post(int to, int tag, std::string text) {
#ifdef EVOROF_WITH_MPI
  if (!joined) throw std::logic_error("distributed::Post without MPI");
  DropDelivered();
  posted.push_back({MPI_REQUEST_NULL, std::move(text)});
  Posted& p = posted.back();
  Check(
      MPI_Isend(p.text.data(), Count(p.text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD, &p.request),
      "send");
#else
  (void)to;
  (void)tag;
  (void)text;
  throw std::logic_error("distributed::Post without MPI");
#endif
}

void CompletePosts() {
#ifdef EVOROF_WITH_MPI
  while (!posted.empty()) {
    Wait(posted.front().request, "send");
    posted.pop_front();
  }
#endif
}

std::string Receive(int tag, int& from) {
#ifdef EVOROF_WITH_MPI
  if (!joined) throw std::logic_error("distributed::Receive without MPI");
  MPI_Status status;
  int waiting = 0, polls = 0;
  while (true) {
    Check(MPI_Iprobe(MPI_ANY_SOURCE, tag, MPI_COMM_WORLD, &waiting, &status), "probe");
    if (waiting) break;
    Pause(polls);
  }
  int n = 0;
  MPI_Get_count(&status, MPI_CHAR, &n);
  std::string text(static_cast<std::size_t>(n), '\0');
  Check(
      MPI_Recv(text.data(), n, MPI_CHAR, status.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
      "receive");
  from = status.MPI_SOURCE;
  return text;
#else
  (void)tag;
  (void)from;
  throw std::logic_error("distributed::Receive without MPI");
#endif
}

bool Waiting(int tag) {
#ifdef EVOROF_WITH_MPI
  if (!joined) return false;
  int flag = 0;
  Check(MPI_Iprobe(MPI_ANY_SOURCE, tag, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE), "probe");
  return flag != 0;
#else
  (void)tag;
  return false;
#endif
}

bool ErrorsCollective() { return errors_collective; }
void SetErrorsCollective(bool collective) { errors_collective = collective; }

}  // namespace evorof::distributed
