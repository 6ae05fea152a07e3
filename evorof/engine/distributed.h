#pragma once
// The processes of one job started by an MPI launcher (mpirun, srun): their
// number, this process's rank, and the few collective operations the engine,
// `evorof run` and `evorof sweep` need (docs/distributed.md). Messages are
// text (genomes, records, checkpoints are text already).
//
// Without MPI (built with -DEVOROF_MPI=OFF, or a process not started by a
// launcher) there is one process of rank 0 and every operation is local.

#include <string>
#include <vector>

namespace evorof::distributed {

/// True when built with MPI (EVOROF_MPI).
bool Built();
/// Joins the MPI job when this process was started by an MPI launcher (its
/// environment says so: OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE) and
/// EVOROF_NO_MPI is not set; then sets EVOROF_NO_MPI=1 so that the child
/// processes this one starts (sweep runs, external environments) stay out of
/// it. Call once, first thing in main. Built without MPI, a process started as one of
/// several ranks prints one line and exits with code 2.
void Initialize(int* argc, char*** argv);
/// True when this process joined an MPI job (of one rank, perhaps).
bool Joined();
/// Leaves the MPI job (when joined); call at the end of main.
void Finalize();
/// Ends every process of the job with `code` (after an error only this process had).
[[noreturn]] void Abort(int code);

/// Processes in the job (1 without MPI) and this one's rank (0 ... Size() - 1).
int Size();
int Rank();
/// "rank R of N on HOST" (for logs).
std::string Describe();

/// Collective: every rank gets root's `text`.
std::string Broadcast(const std::string& text, int root = 0);
/// Collective: every rank gets every rank's `text`, in rank order.
std::vector<std::string> AllGather(const std::string& text);
/// Collective: rank 0 gets every rank's `text` in rank order; the others an empty list.
std::vector<std::string> Gather(const std::string& text);
/// Collective: waits for every rank.
void Barrier();
/// Point to point: `text` to rank `to` under `tag`.
void Send(int to, int tag, const std::string& text);
/// Point to point without waiting for the receiver: `text` to rank `to` under `tag`, sent
/// while this rank goes on (in order with this rank's other sends to `to`). A blocking Send
/// of even a small message may wait until the receiver looks for it.
void Post(int to, int tag, std::string text);
/// Waits until every Post of this rank has been delivered.
void CompletePosts();
/// Point to point: waits for a message under `tag` from any rank; `from` gets its sender.
std::string Receive(int tag, int& from);
/// True when a message under `tag` is waiting (Receive then takes it without waiting).
bool Waiting(int tag);

/// Whether an error seen now is seen by every rank alike (a bad input all of them read, an
/// evaluation error all of them got): then rank 0 reports it and every rank leaves the job
/// normally; otherwise the rank that saw it reports it and ends the job (Abort).
bool ErrorsCollective();
void SetErrorsCollective(bool collective);

}  // namespace evorof::distributed
