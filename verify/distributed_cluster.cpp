#include "verify/distributed_cluster.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <list>
#include <thread>
#include <stdexcept>

#ifdef SLIVER_HAVE_MPI
#define OMPI_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace sliver::verify::distributed {

bool Cluster::launched_by_mpi() {
  // Open MPI's mpirun, MPICH/Hydra and Slurm (PMI-1/2, PMIx) each set one of these in every rank.
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

#ifdef SLIVER_HAVE_MPI

namespace {

// Sends in flight, with the bytes they read. Sends never block: two ranks each sending a message
// larger than MPI's eager limit to the other (rank 0 a chunk, a rank its result) would otherwise wait
// for each other forever.
struct PendingSend {
  MPI_Request request;
  std::vector<std::byte> data;
};
std::list<PendingSend>& pending_sends() {
  // Never destroyed: finalize_at_exit (an atexit handler) still needs it after static destructors.
  static auto* pending = new std::list<PendingSend>;
  return *pending;
}

void complete_sends(bool wait) {
  auto& pending = pending_sends();
  for (auto it = pending.begin(); it != pending.end();) {
    int done = 0;
    if (wait) MPI_Wait(&it->request, MPI_STATUS_IGNORE), done = 1;
    else MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
    it = done ? pending.erase(it) : std::next(it);
  }
}

void finalize_at_exit() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized) return;
  complete_sends(true);
  MPI_Finalize();
}

}  // namespace

Cluster* Cluster::get() {
  static Cluster* cluster = []() -> Cluster* {
    if (!launched_by_mpi()) return nullptr;
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    std::atexit(finalize_at_exit);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return new Cluster(rank, size);  // lives until exit (MPI is finalised then)
  }();
  return cluster;
}

void Cluster::send(int to, int tag, std::vector<std::byte> data) {
  complete_sends(false);
  auto& p = pending_sends().emplace_back();
  p.data = std::move(data);
  MPI_Isend(p.data.data(), static_cast<int>(p.data.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD, &p.request);
}

Message Cluster::receive(int from) {
  MPI_Status status;
  // Polling with a growing pause instead of MPI_Probe: Open MPI's blocking calls spin, taking a core
  // from this rank's (and, when oversubscribed, the other ranks') oneTBB threads while it waits.
  auto pause = std::chrono::microseconds(5);
  for (int flag = 0;;) {
    MPI_Iprobe(from < 0 ? MPI_ANY_SOURCE : from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag) break;
    complete_sends(false);
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(500));
  }
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  Message m;
  m.source = status.MPI_SOURCE;
  m.tag = status.MPI_TAG;
  m.data.resize(static_cast<std::size_t>(count));
  MPI_Recv(m.data.data(), count, MPI_BYTE, m.source, m.tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return m;
}

std::optional<Message> Cluster::poll() {
  complete_sends(false);
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return std::nullopt;
  return receive(status.MPI_SOURCE);
}

#else

Cluster* Cluster::get() { return nullptr; }
void Cluster::send(int, int, std::vector<std::byte>) { throw std::logic_error("built without MPI"); }
Message Cluster::receive(int) { throw std::logic_error("built without MPI"); }
std::optional<Message> Cluster::poll() { throw std::logic_error("built without MPI"); }

#endif

}  // namespace sliver::verify::distributed
