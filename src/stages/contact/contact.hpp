// Solid contact, one module: the bodies against the walls and the static
// obstacles (Eqs. 17-18: walls.cpp, and the contact passes of passes.cpp),
// against each other (bodies.cpp), and the fluid against the bodies (Eqs.
// 19-20: prevent_penetration.cpp); virtual_boundary.cpp is the stage that runs
// the solid passes in order. A soft body's particles are moved one by one
// (shape matching brings the body back); a rigid body moves as a whole, by the
// one translation that takes its deepest particle on each axis out, so it stays
// on a rigid motion through every contact. What the files share is here.
#pragma once
#include <vector>

#include "backend/array.hpp"
#include "kernels/materials_k.hpp"
#include "model/scene.hpp"
#include "state/simulation.hpp"

namespace floe::contact {

/// Passes of body-body contact per step (each halves what overlap is left where
/// one of the two cannot move).
constexpr int kContactPasses = 8;

/// Per material: the shrunk walls P_min, P_max (Eq. 17) and the damping d.
struct Walls {
  double lo[kMaxMaterials], hi[kMaxMaterials][3], d[kMaxMaterials];
  int solid[kMaxMaterials];  // an immiscible liquid meets the walls as fluid does
};

Walls shrunk_walls(const Scene& s);

/// What the contact kernel leaves, summed or maximised over the particles: per
/// body P_0 - P (Eq. 18) and the deepest move along +x, +y, +z, -x, -y, -z
/// (rigid bodies); per pair (b, o) of bodies the outward normals of o at b's
/// particles inside o, and their count; per body (kCarried each) the mesh
/// obstacles' deepest move of it along the six directions, then their fastest
/// speed along each where they moved it (0 for a still one).
struct ContactSums {
  std::vector<double> pushed, deepest, pairs, carried;
};
constexpr int kCarried = 12;

/// 1 for each rigid body (is_rigid), 0 for the others.
std::vector<int> rigid_bodies(const Simulation& sim);

/// A per-body flag list on the backend, for the kernels.
Array<int> on_backend(const Simulation& sim, const std::vector<int>& flags);

/// How each rigid body moves after a contact pass: its deepest move out on
/// each axis less its deepest move back, kept where the walls leave it room;
/// a body with no room on an axis (turned wider than the shrunk box) is
/// squeezed, for unsqueeze.
struct RigidMoves {
  std::vector<double> t;
  std::vector<int> squeezed;
};

RigidMoves rigid_moves(Simulation& sim, const std::vector<double>& deepest);

void translate_rigid_bodies(Simulation& sim, const std::vector<double>& t);

/// What one contact pass meets and does.
struct Pass {
  bool bodies = true, walls = true;  // other bodies' volumes; walls and obstacles
  bool velocities = true;            // Eqs. 18-19 and the pair sums, or the positions alone
  double dt = 0;                     // the step's, for the moving obstacles' velocity
};

ContactSums contact_pass(Simulation& sim, Pass pass);

/// A rigid body squeezed between two walls (turned so that it is wider than
/// the shrunk box on an axis): its particles are moved inside one by one and
/// the body takes the best rigid motion of where they went (Eqs. 9-10, alpha
/// 1), which turns it away from the walls; a few rounds, then the translation.
void unsqueeze(Simulation& sim, std::vector<int> which);

/// The pressure solve sees a rigid body as liquid: against a wall the body's own
/// pressure pushes on the wall, and the wall pushes back as it would on a liquid
/// column that spreads, so a body resting against a side wall slides off it, and
/// the spreading turns it. A wall holds a rigid body but does not push it away
/// (Eq. 18 with gamma 0; the bounce is rigid_wall_impulses'): each wall's push
/// on the body this step is kept only as far as it stops the body moving into
/// the wall, and what it keeps holds the body against turning as far as its
/// contact patch reaches (patch_turn). The particles lose the velocity and
/// the spin, and the distance and the turn they made this step.
void hold_against_walls(Simulation& sim, double dt);

/// Eq. 18 for a rigid body as a whole: where the walls or an obstacle moved it
/// back along an axis (t, this step) while its centre was moving into them,
/// its velocity along that axis comes back gamma times reversed, and along the
/// other axes loses the share d (friction); an impulse on the body, its spin
/// kept. A body that met the wall no faster than two steps of gravity bring
/// is resting on it, not landing: it stops there (gamma 0), or it would hop
/// off the floor every step. Adds the velocity changes to kick.
void rigid_wall_impulses(Simulation& sim, const std::vector<double>& t, double dt,
                         std::vector<double>& kick);

/// A mesh obstacle that moved a rigid body out of it along a direction gives
/// the body's centre at least its own speed along it (0 for a still one: the
/// body stops moving into it; no bounce), so a paddle carries what it hits and
/// what it pushed keeps going when it stops. Adds the velocity changes to kick,
/// which holds the others' already.
void collider_impulses(Simulation& sim, const std::vector<double>& carried,
                       std::vector<double>& kick);

/// Two bodies in contact exchange one impulse along the pair's mean normal,
/// as two rigid bodies with the restitution of their mean bounce would: the
/// relative velocity of their centres along it goes, and comes back gamma
/// times; momentum is kept. Adds the velocity changes to kick.
void pair_impulses(const Simulation& sim, const std::vector<double>& pairs,
                   std::vector<double>& kick);

/// Bodies pressed apart: one pass of body against body with its velocity
/// sums, then rounds of walls and bodies on the positions alone; the pairs'
/// contact sums for pair_impulses.
std::vector<double> separate_bodies(Simulation& sim);

}  // namespace floe::contact
