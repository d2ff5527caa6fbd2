// Cut planes that follow the work: where the planes between ranks go along
// each axis so that every rank's share of particles and cells is as even as
// planes allow, and the re-cut that moves them (particles to their new owners,
// the grid, halos and solvers rebuilt on the new boxes).
#pragma once
#include "floe/simulation.hpp"

namespace floe {

/// \brief How evenly the particles and cells lie over the ranks (one allreduce).
struct RankBalance {
  double particles_max = 0, particles_mean = 0;
  double cells_max = 0, cells_mean = 0;
  double particle_ratio() const { return particles_mean > 0 ? particles_max / particles_mean : 1; }
  double cell_ratio() const { return cells_mean > 0 ? cells_max / cells_mean : 1; }
};
RankBalance rank_balance(Simulation& sim);

/// \brief The work of each plane of cells across each axis: its particles plus
/// a fifth of one per cell (the grid stages visit every cell), over all ranks.
std::array<std::vector<double>, 3> work_planes(Simulation& sim);

/// \brief Moves the cut planes to `cuts` on the rank grid `dims`: particles go
/// to their new owners; the grid, the halo and the solvers are built anew on
/// the new boxes (the pressure's warm start with them); the level set is rebuilt.
void apply_cuts(Simulation& sim, const Int3& dims, const Cuts& cuts);

/// \brief Of rank grids alike in halo (least_cut_grids), the one that cuts most
/// often across the axes along which `work` (work_planes) lies most evenly.
Int3 evenest_grid(const std::vector<Int3>& grids, const std::array<std::vector<double>, 3>& work);

/// \brief Re-cuts by work (cuts_by_work on work_planes); true when the planes moved.
bool rebalance(Simulation& sim);

/// \brief The first cut (domain.balance.start): where domain.ranks leaves the
/// rank grid open, the evenest of the least-halo grids for the seeded work, and
/// its planes by work.
void balance_at_start(Simulation& sim);

}  // namespace floe
