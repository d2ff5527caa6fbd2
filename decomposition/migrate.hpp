// Particle migration: after advection, particles that left this rank's box go
// to the neighbour (of 26) that owns them now.
#pragma once
#include "decomposition/decomposition.hpp"
#include "floe/grid.hpp"
#include "floe/particles.hpp"

namespace floe {

/// \brief Moves particles to their owning neighbours; returns how many moved on all ranks.
/// Counts the leavers first (one allreduce) and returns at once when none leave.
Index migrate_particles(const Exec& ex, const Decomposition& dec, const GridView& v,
                        ParticleSet& p);

}  // namespace floe
