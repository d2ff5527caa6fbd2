// Eqs. 17-18 and solid-solid contact, the stage (contact.hpp says where each
// part lives): the walls hold the rigid bodies, the contact passes keep every
// solid particle inside the walls shrunk by lambda h, out of the obstacles grown
// by it and out of the other bodies' volumes, then the bodies take their
// velocity changes.
#include <vector>

#include "stages/contact/contact.hpp"
#include "stages/body_sums.hpp"
#include "stages/stages.hpp"

namespace floe {

using namespace contact;

void virtual_boundary(Simulation& sim, double dt) {
  int nb = int(sim.bodies.size());
  if (nb == 0) return;
  hold_against_walls(sim, dt);
  // Walls first, then the other bodies (a body the walls moved may now
  // overlap another), each pass with its velocity changes.
  ContactSums c = contact_pass(sim, Pass{false, true, true, dt});
  RigidMoves walls = rigid_moves(sim, c.deepest);
  translate_rigid_bodies(sim, walls.t);
  unsqueeze(sim, walls.squeezed);
  std::vector<double> pairs = separate_bodies(sim);
  // Eq. 18: a soft body takes the velocity change gamma (P_0 - P), summed over
  // its penetrating particles (contact sums them for soft bodies only) and
  // spread over its N particles per step; a rigid body its impulse off the
  // walls; and both the impulses of the bodies they touch.
  std::vector<double> kick(3 * nb, 0.0);
  pair_impulses(sim, pairs, kick);
  rigid_wall_impulses(sim, walls.t, dt, kick);
  collider_impulses(sim, c.carried, kick);
  bool any = false;
  for (int b = 0; b < nb; ++b) {
    const Body& body = sim.bodies[b];
    double gamma = sim.scene.materials[body.material].bounce;
    for (int a = 0; a < 3; ++a) {
      double& k = kick[3 * b + a];
      if (body.members > 0) k += gamma * c.pushed[3 * b + a] / (body.members * dt);
      any = any || k != 0;
    }
  }
  if (any) add_body_velocity(sim, kick);
}

}  // namespace floe
