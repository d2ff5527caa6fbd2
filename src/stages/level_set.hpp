// The level set's parts (build_level_set.cpp), for p2g, which splats the
// liquid fraction with its faces and moves it in their rounds.
#pragma once
#include "state/simulation.hpp"

namespace floe {

/// The liquid particles' count at the cell centres into g.fraction (zeroed
/// first), trilinear: summed across ranks it makes the fraction.
void splat_fraction(Simulation& sim);
/// The summed count as the fraction of a full cell (0 in walls and past open faces).
void normalise_fraction(Simulation& sim);
/// The cell kinds: solid, liquid where the fraction passes 1/2, else air (a
/// cell whose centre a mesh holds first takes its most open neighbour's fraction).
void mark_cells(Simulation& sim);

}  // namespace floe
