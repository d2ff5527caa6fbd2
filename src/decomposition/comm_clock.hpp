// Time spent in communication, per kind: halo exchanges (pack, MPI, unpack)
// and the allreduces of the step (CG dot products, body sums, the time step).
// PETSc's own messages are not in it. A Clock belongs to the decomposition
// whose communicator it times (Decomposition::clock); the halos and solvers
// built from that decomposition share it.
#pragma once
#include <mpi.h>

namespace floe::comm {

enum Kind { kHalo = 0, kAllreduce = 1, kKinds = 2 };

/// \brief Seconds this rank has spent in communication of each kind, and how
/// many (a halo exchange is one round: any number of fields, every neighbour
/// at once; the gathered multigrid level's allgather counts with the
/// allreduces). run() zeroes it.
struct Clock {
  double seconds[kKinds] = {0, 0};
  long long calls[kKinds] = {0, 0};
  // What the halo rounds sent: bytes and messages (one a neighbour a round),
  // the counts docs/scaling.md's model of a step on a cluster is checked against.
  long long halo_bytes = 0, halo_messages = 0;
  void reset() { *this = Clock{}; }
};

/// \brief Adds the lifetime of the scope to clock's kind k (none when clock is
/// null), and one call unless `counts` is false (the first half of a halo
/// round, whose second half counts it).
class Timed {
 public:
  Timed(Clock* clock, Kind k, bool counts = true)
      : clock_(clock), k_(k), counts_(counts), t0_(MPI_Wtime()) {}
  ~Timed() {
    if (!clock_) return;
    clock_->seconds[k_] += MPI_Wtime() - t0_;
    if (counts_) ++clock_->calls[k_];
  }
  Timed(const Timed&) = delete;
  Timed& operator=(const Timed&) = delete;

 private:
  Clock* clock_;
  Kind k_;
  bool counts_;
  double t0_;
};

/// \brief MPI_Allreduce of doubles, timed on clock as kAllreduce.
inline void allreduce(const double* in, double* out, int n, MPI_Op op, MPI_Comm comm,
                      Clock* clock) {
  Timed t(clock, kAllreduce);
  MPI_Allreduce(in, out, n, MPI_DOUBLE, op, comm);
}

}  // namespace floe::comm
