// Sec. 5.3: a solid particle at or above its melting point leaves its body and
// becomes fluid of the melt material; the bodies' rest data are rebuilt from
// the members that remain, the same on every rank.
#include "stages/body_sums.hpp"
#include "backend/for_each.hpp"
#include "stages/stages.hpp"
#include "kernels/heat_k.hpp"

namespace floe {

void melt(Simulation& sim, double) {
  MaterialTable t = sim.materials;
  const ParticleView P = sim.particles.view();
  Array<int> changed(sim.exec, sim.particles.size());
  int* ch = changed.data();
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    ch[p] = melt_particle(t, P.temperature[p], P.body[p], P.material[p]) ? 1 : 0;  // Sec. 5.3
  });
  long long total = members_left(sim, changed);
  if (total == 0) return;
  sim.report.melted += total;
  rebuild_body_rest(sim);
}

}  // namespace floe
