// Particle migration: after advection, particles that left this rank's box go
// to the neighbour (of 26) that owns them now.
#pragma once
#include <vector>

#include "decomposition/decomposition.hpp"
#include "model/grid.hpp"
#include "model/particles.hpp"

namespace floe {

/// \brief Sends the particles listed per direction code (27 lists; (dx+1) +
/// 3 (dy+1) + 9 (dz+1)) to those neighbours; returns what the neighbours sent.
std::vector<HostParticles> exchange_particles(const Exec& ex, const Decomposition& dec,
                                              ParticleSet& p,
                                              const std::vector<std::vector<Index>>& out);

/// \brief Copies of the neighbours' particles that lie within `margin` [m] of
/// this rank's box (only body particles when bodies_only), for neighbour searches
/// that cross the rank boundary. The originals stay where they are.
ParticleSet ghost_copies(const Exec& ex, const Decomposition& dec, const GridView& v,
                         ParticleSet& p, double margin, bool bodies_only);

/// \brief Sends every particle to the rank that owns its cell under `dec`, any
/// rank (after the cut planes moved), in a fixed order: by sending rank, then
/// as they were. `h`: the cell size.
void redistribute_particles(const Exec& ex, const Decomposition& dec, double h, ParticleSet& p);

/// \brief The owned cells of `in` (on `from`'s boxes, laid out as `vin`) written
/// into `out` (on `to`'s boxes, as `vout`), each cell sent to its new owner,
/// any rank (after the cut planes moved). Ghost cells of `out` are left as they are.
void redistribute_cells(const Decomposition& from, const GridView& vin, const Array<double>& in,
                        const Decomposition& to, const GridView& vout, Array<double>& out);

/// \brief Moves particles to their owning neighbours; returns how many moved on all ranks.
/// Counts the leavers first (one allreduce) and returns at once when none leave.
Index migrate_particles(const Exec& ex, const Decomposition& dec, const GridView& v,
                        ParticleSet& p);

}  // namespace floe
