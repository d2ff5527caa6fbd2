// Time spent in communication, per kind, summed over the run on this rank:
// halo exchanges (pack, MPI, unpack) and the allreduces of the step (CG dot
// products, body sums, the time step). PETSc's own messages are not in it.
#pragma once
#include <mpi.h>

namespace floe::comm {

enum Kind { kHalo = 0, kAllreduce = 1, kKinds = 2 };

/// \brief Seconds this rank has spent in communication of kind k (run() sets them to 0).
inline double& seconds(Kind k) {
  static double s[kKinds] = {0, 0};
  return s[k];
}
/// \brief How many of them (a halo exchange is one round: any number of fields,
/// every neighbour at once; the gathered multigrid level's allgather counts
/// with the allreduces).
inline long long& calls(Kind k) {
  static long long n[kKinds] = {0, 0};
  return n[k];
}

/// \brief Adds the lifetime of the scope to seconds(k).
class Timed {
 public:
  explicit Timed(Kind k) : k_(k), t0_(MPI_Wtime()) {}
  ~Timed() {
    seconds(k_) += MPI_Wtime() - t0_;
    ++calls(k_);
  }
  Timed(const Timed&) = delete;
  Timed& operator=(const Timed&) = delete;

 private:
  Kind k_;
  double t0_;
};

/// \brief MPI_Allreduce of doubles, timed as kAllreduce.
inline void allreduce(const double* in, double* out, int n, MPI_Op op, MPI_Comm comm) {
  Timed t(kAllreduce);
  MPI_Allreduce(in, out, n, MPI_DOUBLE, op, comm);
}

}  // namespace floe::comm
