// The stages of one substep. Each is a free function stage(sim, dt) in the file
// of the same name; pipeline.cpp lists them in order (docs/design.md, "One step").
#pragma once
#include <stdexcept>

#include "kernels/obstacles_k.hpp"
#include "state/simulation.hpp"

namespace floe {

/// \brief A linear solve that did not converge. Thrown before any particle has
/// moved in the step, so the driver can retry the step with a smaller dt.
class SolveFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief Sends particles that left this rank's box to their new owners.
void migrate(Simulation& sim, double dt);
/// \brief Moving obstacles to where their motion puts them at the step's
/// end: their cells, distance and fill again, their velocity on their faces.
void move_obstacles(Simulation& sim, double dt);
/// \brief Each mesh obstacle's pose at the step's start and end (2 k, 2 k + 1),
/// on the backend, and with it what a particle meets them at: their velocity
/// over the step (the contact passes, move_obstacles). Null where none moves.
struct ObstacleMotion {
  Array<Pose> poses;
  ColliderMotion at;
};
ObstacleMotion obstacle_motion(const Simulation& sim, double dt);
/// \brief Sources (sources:): lets in their liquid, at their rate or up to a
/// full shape, and sets the free liquid in their cells to their velocity.
void emit(Simulation& sim, double dt);
/// \brief Removes the free liquid's particles past an open face or in a sink.
void drain(Simulation& sim, double dt);
/// \brief Every few steps, puts this rank's particles in the order of their cells.
void sort_particles(Simulation& sim, double dt);
/// \brief Particle → MAC faces: momentum and weights, normalised, extrapolated;
/// keeps a copy as the FLIP base u_old (Alg. 1 line 4). The liquid fraction
/// goes with the faces, in their rounds (mark_level_set marks the cells from it).
void p2g(Simulation& sim, double dt);
/// \brief MultiFLIP: the air particles to the air's own face velocities (with air only).
void p2g_air(Simulation& sim, double dt);
/// \brief flip.predict_pressure: the last pressure's push, sampled at the
/// middle of each free liquid particle's move, added to its velocity.
void predict_pressure(Simulation& sim, double dt);
/// \brief Gravity on every face that is not a wall.
void apply_forces(Simulation& sim, double dt);
/// \brief Liquid fraction and cell kinds from the particles, wherever in the
/// extent they lie (Alg. 1 line 5).
void build_level_set(Simulation& sim, double dt);
/// \brief The step's level set: cell kinds from the fraction p2g left (Alg. 1 line 5).
void mark_level_set(Simulation& sim, double dt);
/// \brief Makes the face velocities divergence-free on liquid cells; ghost-fluid
/// free surface (p = 0 at the interface), solved by the pressure solver.
void project_pressure(Simulation& sim, double dt);
/// \brief Moves the particles outside bodies out of over-full cells and into
/// holes (flip.density_projection, Kugelstadt et al. 2021: a solve with the
/// projection's operator), then rebuilds the level set from where they are.
void project_density(Simulation& sim, double dt);
/// \brief project_density with the share and the solve's tolerance given (0:
/// the scene's; the seeding's settling takes share 1 at the scene's tolerance).
/// `in_step`: between p2g and g2p, where APIC's g2p reads each particle's shift
/// from its velocity (the settling keeps the seeded velocities).
void project_density_by(Simulation& sim, double share, double rtol, bool in_step = false);
/// \brief Extends the velocity a few cells past the liquid, into air and walls.
void extrapolate_velocity(Simulation& sim, double dt);
/// \brief MAC faces → particles, PIC/FLIP blend (Eq. 3) or APIC, then the move
/// (Alg. 1 line 1, Eq. 12), kept in the domain: the bodies' by their own new
/// velocity, the free liquid straight by the new velocity read (APIC's own,
/// FLIP's the grid's at the particle) but by RK2 through the grid velocity
/// within about a cell of a wall or a mesh (flip.move).
void g2p_advect(Simulation& sim, double dt);

/// \brief Shape matching of every body: sums, one allreduce, R and goals, then
/// x* = x + alpha (g - x) and the velocity blend (Alg. 1 l.7-11, Eqs. 8-16).
void shape_match(Simulation& sim, double dt);
/// \brief Keeps bodies inside walls shrunk by lambda h and bounces them (Eqs. 17-18).
void virtual_boundary(Simulation& sim, double dt);
/// \brief Fluid particles stop moving into bodies; bodies take the impulse (Eqs. 19-20).
void prevent_penetration(Simulation& sim, double dt);

/// \brief Heat: particle temperatures to the grid, one implicit diffusion step
/// (Eq. 21), the change back to the particles.
void diffuse_heat(Simulation& sim, double dt);
/// \brief Solid particles at their melting point become fluid; bodies rebuild
/// their rest data from what remains (Sec. 5.3).
void melt(Simulation& sim, double dt);

/// \brief Alg. 2: particles of an immiscible liquid that strayed too far from
/// their body leave its constraint as free fluid (Sec. 6).
void release_immiscible(Simulation& sim, double dt);

/// \brief Extrapolates face velocities u from their valid faces (valid 1),
/// `layers` cells deep; layer s's faces are left marked 2 + s. `with`, where
/// given, is extrapolated from the same faces alike. A round then refreshes u's
/// ghosts from their owners (`refresh`; without it, and for `with` always, a
/// ghost face keeps what this rank grew there from the ghost layers it holds).
void extrapolate_faces(Simulation& sim, std::array<Array<double>, 3>& u,
                       std::array<Array<int>, 3>& valid, int layers,
                       std::array<Array<double>, 3>* with = nullptr, bool refresh = true);

}  // namespace floe
