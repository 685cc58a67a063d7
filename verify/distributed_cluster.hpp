// The MPI process group a distributed verify / pave runs on, reduced to what the wave executor needs:
// this process's rank, the number of ranks, and byte messages between ranks.
//
// Cluster::get() initialises MPI only when the process was started by an MPI launcher (mpirun,
// mpiexec, srun: detected from the environment variables they set) and returns nullptr otherwise,
// or when sliver was built without MPI: a plain `sliver ...` never touches MPI. MPI is finalised at
// exit. Only the thread that called get() may send or receive (MPI_THREAD_FUNNELED); the oneTBB
// worker threads never do. Errors keep MPI's default handler: a failed call or a dead peer aborts the
// whole job (mpirun then names the rank that died), so no rank ever prints a partial result.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace sliver::verify::distributed {

struct Message {
  int source = 0;
  int tag = 0;
  std::vector<std::byte> data;
};

class Cluster {
 public:
  // nullptr when not launched by an MPI launcher (or MPI not built in).
  static Cluster* get();
  // True when the environment says an MPI launcher started this process (does not initialise MPI).
  static bool launched_by_mpi();

  int rank() const { return rank_; }
  int size() const { return size_; }
  void send(int to, int tag, std::vector<std::byte> data);  // returns at once (completed in the background)
  Message receive(int from);            // blocking; from < 0: any rank
  std::optional<Message> poll();        // a message from any rank if one has arrived

 private:
  Cluster(int rank, int size) : rank_(rank), size_(size) {}
  int rank_, size_;
};

// True on the ranks other than 0 of an MPI job: they only decide boxes for rank 0 and print nothing.
inline bool worker_rank() {
  Cluster* c = Cluster::launched_by_mpi() ? Cluster::get() : nullptr;
  return c != nullptr && c->rank() != 0;
}

}  // namespace sliver::verify::distributed
