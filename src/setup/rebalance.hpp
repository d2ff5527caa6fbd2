// The re-cut: the cut planes moved to where the work is (decomposition/balance.hpp
// says where), the particles sent to their new owners, the grid, the halo and
// the solvers built anew on the new boxes.
#pragma once

#include "decomposition/balance.hpp"
#include "state/simulation.hpp"

namespace floe {

/// \brief Moves the cut planes to `cuts` on the rank grid `dims`: particles go
/// to their new owners; the grid, the halo and the solvers are built anew on
/// the new boxes, the pressure (the next solve's first guess) moved to its cells'
/// new owners; the level set is rebuilt.
void apply_cuts(Simulation& sim, const Int3& dims, const Cuts& cuts);

/// \brief Cuts for the work now (domain.balance): on the scene's rank grid where
/// domain.ranks gives one, else on grid_for_work's, halfway from an even share
/// to `above` with the particles `ahead` seconds on; true when the grid or its
/// planes moved.
bool rebalance(Simulation& sim, double ahead = 0);

}  // namespace floe
