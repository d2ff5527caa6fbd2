// Bodies against bodies: pressed apart along the other body's outward normal,
// then one impulse per touching pair.
#include "stages/contact/contact.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "backend/for_each.hpp"
#include "decomposition/comm_clock.hpp"
#include "kernels/contact_k.hpp"
#include "kernels/shape_match_k.hpp"
#include "model/bodies.hpp"
#include "stages/body_sums.hpp"
#include "stages/stages.hpp"
#include "state/make_grid.hpp"

namespace floe::contact {

void pair_impulses(const Simulation& sim, const std::vector<double>& pairs,
                   std::vector<double>& kick) {
  int nb = int(sim.bodies.size());
  for (int b = 0; b < nb; ++b)
    for (int o = b + 1; o < nb; ++o) {
      const double *bo = &pairs[4 * (Index(b) * nb + o)], *ob = &pairs[4 * (Index(o) * nb + b)];
      if (bo[3] + ob[3] == 0) continue;
      const Body &B = sim.bodies[b], &O = sim.bodies[o];
      if (!(B.mass > 0 && O.mass > 0)) continue;
      double n[3], len = 0, vn = 0;  // from o towards b
      for (int a = 0; a < 3; ++a) n[a] = bo[a] - ob[a], len += n[a] * n[a];
      if (!(len > 0)) continue;
      for (int a = 0; a < 3; ++a)
        n[a] /= std::sqrt(len), vn += (B.velocity[a] - O.velocity[a]) * n[a];
      if (vn >= 0) continue;  // separating
      double e =
          0.5 * (sim.scene.materials[B.material].bounce + sim.scene.materials[O.material].bounce);
      double j = -(1 + e) * vn / (1 / B.mass + 1 / O.mass);
      for (int a = 0; a < 3; ++a) {
        kick[3 * b + a] += j * n[a] / B.mass;
        kick[3 * o + a] -= j * n[a] / O.mass;
      }
    }
}

std::vector<double> separate_bodies(Simulation& sim) {
  int nb = int(sim.bodies.size());
  std::vector<double> pairs(4 * nb * nb, 0.0);
  if (nb > 1) {
    ContactSums touching = contact_pass(sim, Pass{true, false, true});
    translate_rigid_bodies(sim, rigid_moves(sim, touching.deepest).t);
    pairs = touching.pairs;
  }
  // A body pressed between another and a wall moves out by half the overlap
  // per pass, and the walls take it back: a few rounds of the two, positions
  // only, close what is left, the walls last.
  bool any_pair = false;
  for (double n : pairs) any_pair = any_pair || n != 0;
  for (int round = 1; round < kContactPasses && any_pair; ++round)
    for (Pass p : {Pass{false, true, false}, Pass{true, false, false}})
      translate_rigid_bodies(sim, rigid_moves(sim, contact_pass(sim, p).deepest).t);
  if (any_pair)
    translate_rigid_bodies(sim, rigid_moves(sim, contact_pass(sim, Pass{false, true, false}).deepest).t);
  return pairs;
}

}  // namespace floe::contact
