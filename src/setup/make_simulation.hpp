// A run's first state: the scene on the ranks, the particles seeded, the
// bodies' rest shapes and the level set built, the cut planes where the work is.
#pragma once
#include <mpi.h>

#include "backend/exec.hpp"
#include "model/scene.hpp"
#include "state/simulation.hpp"

namespace floe {

/// \brief Builds the state for a scene on the ranks of comm and seeds the particles.
Simulation make_simulation(const Scene& scene, MPI_Comm comm, const Exec& ex);

/// \brief Seeds this rank's particles: particles_per_cell jittered per cell of
/// every fluid block, the same global set on any number of ranks (Sec. 3.1).
void seed_particles(Simulation& sim);

/// \brief After the seeding's settling moved the free particles: each one's
/// velocity is its block's where it is now (a spinning block's v + w x (x - c)).
void follow_seeded_velocities(Simulation& sim);

}  // namespace floe
