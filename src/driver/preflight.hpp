// Checks made before any rank allocates: the busiest rank's box within the grid's
// index and its memory within the machine's (src/driver/preflight.cpp says how
// the estimate is made).
#pragma once
#include <mpi.h>

#include "backend/exec.hpp"
#include "model/scene.hpp"

namespace floe {

/// Bytes a rank holds per cell of its box (ghost layers included) and per
/// particle at its peak: the 64^3 dam break on the CPU at 1, 8 and 27 particles a
/// cell peaked at 70.7, 95.3 and 163.7 MiB (60 B a particle, about 188 a cell).
constexpr double kBytesPerCell = 200, kBytesPerParticle = 64;

/// \brief What the busiest rank of the even cuts holds: cells (with ghosts), an
/// upper bound on its particles, and the bytes they take.
struct RankNeeds {
  double cells = 0, particles = 0, bytes = 0;
};
RankNeeds busiest_rank(const Scene& scene, int ranks);

/// \brief Throws SceneError (at domain) when the busiest rank's box is over 2^32
/// cells, or needs more memory than a rank on the tightest node has (the host's
/// available memory, or the GPU's free memory, over the ranks sharing it).
/// Collective over comm.
void check_fits(const Scene& scene, int ranks, const Exec& ex, MPI_Comm comm);

}  // namespace floe
