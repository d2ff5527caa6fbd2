// Cut planes that follow the work: how the particles and cells lie over the
// ranks, and where the planes between ranks go along each axis so that every
// rank's share is as even as planes allow. The re-cut that moves them is
// setup/rebalance.hpp.
#pragma once
#include <array>
#include <functional>
#include <vector>

#include "backend/exec.hpp"
#include "decomposition/decomposition.hpp"
#include "model/particles.hpp"

namespace floe {

/// \brief How evenly the particles and cells lie over the ranks (one allreduce).
struct RankBalance {
  double particles_max = 0, particles_mean = 0;
  double cells_max = 0, cells_mean = 0;
  double particle_ratio() const { return particles_mean > 0 ? particles_max / particles_mean : 1; }
  double cell_ratio() const { return cells_mean > 0 ? cells_max / cells_mean : 1; }
};
RankBalance rank_balance(const Decomposition& dec, Index particles);

/// \brief The work of each plane of cells across each axis: its particles plus
/// a fifth of one per cell (the grid stages visit every cell), over all ranks
/// (cells of size h).
std::array<std::vector<double>, 3> work_planes(const Exec& ex, const Decomposition& dec,
                                               ParticleSet& particles, double h);

/// \brief The busiest rank's particles over the mean were the planes `cuts` of
/// the rank grid `dims` in place, with the particles where their velocities
/// take them in `ahead` seconds: one pass over the particles, one allreduce.
double particle_imbalance(const Exec& ex, const Decomposition& dec, ParticleSet& particles,
                          double h, const Int3& dims, const Cuts& cuts, double ahead = 0);

/// \brief A rank grid with its planes by work, and the particle imbalance they leave.
struct GridCut {
  Int3 dims{1, 1, 1};
  Cuts cuts;
  double imbalance = -1;
};

/// \brief Of `grids` (those that fit, by halo: grids_by_halo), the evenest of
/// the least halo whose planes by `work` leave the busiest rank at most `good`
/// times the mean particles, as `imbalance` measures it; where none does, the
/// evenest of all.
GridCut grid_for_work(const Int3& cells, const std::vector<Int3>& grids,
                      const std::array<std::vector<double>, 3>& work, double good,
                      const std::function<double(const Int3&, const Cuts&)>& imbalance);

}  // namespace floe
