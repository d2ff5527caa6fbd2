// What a user relies on in every run, checked after a step (floe run --check,
// and the stability suite): finite state, particles kept (by material, up to
// the logged melts and what sources let in and drains took out), inside the
// domain and out of obstacles and rigid bodies, mechanical energy not above
// the start's plus the work of the forces (without sources or moving obstacles,
// which bring energy in), rigid bodies rigid.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "state/simulation.hpp"

namespace floe {

/// \brief The state the invariants compare with: taken once, at the start.
struct Baseline {
  std::vector<long long> count;  // particles per material
  double energy = 0;             // kinetic + potential (gravity less buoyancy), J
  long long melted = 0;          // melts already counted at the start
  long long emitted = 0, removed = 0;  // the particles sources let in and drains took, so far
};

/// \brief The first broken invariant: its name, the step, the rank that saw it
/// (-1 for a global sum), and what was measured.
struct Violation {
  std::string invariant;
  std::int64_t step = 0;
  int rank = -1;
  std::string detail;
  std::string message() const;
};

/// \brief Tolerances of the checks, in one place so they are stated, not buried.
struct Margins {
  double energy = 0.05;    // share of the start's energy the total may rise above it
  double rigid = 5e-3;     // RMS distance of all its particles from the last rigid match,
                           // a share of the body's size (twice its radius of gyration): a
                           // body turned wider than the box is kept in it particle by
                           // particle (0.1 % in block_corner_at_wall); the per-particle
                           // wall clamp this replaced gave 3 %
  double inside = 0.5;     // depth in a rigid body's volume that counts, in particle spacings
  double obstacle = 1e-3;  // depth inside an obstacle counted as inside, in cells
};

Baseline take_baseline(Simulation& sim);

/// \brief Checks every invariant on all ranks (collective); empty when all hold.
std::vector<Violation> check_invariants(Simulation& sim, const Baseline& base,
                                        const Margins& m = {});

/// \brief Per rigid body: RMS distance of its particles from its last rigid
/// match (in cells, every particle of the body), and the fluid particles deeper
/// than `inside_spacings` in its volume (outside the band of Eq. 17).
struct RigidState {
  std::vector<double> rms_cells;
  std::vector<double> size_cells;  // twice the radius of gyration of its rest shape
  std::vector<long long> fluid_inside;
};
RigidState rigid_state(Simulation& sim, double inside_spacings);

/// \brief Kinetic plus potential energy of all particles, the potential taken
/// with gravity less each material's buoyancy (Sec. 7.2.3), above the floor.
double mechanical_energy(Simulation& sim);

}  // namespace floe
