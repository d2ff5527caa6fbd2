#include "backend/for_each.hpp"
#include "stages/stages.hpp"
#include "kernels/faces_k.hpp"

namespace floe {

void apply_forces(Simulation& sim, double dt) {
  MacGrid& g = sim.grid;
  GridView v = g.view;
  const int* solid = g.solid.data();
  for (int a = 0; a < 3; ++a) {
    double dv = sim.scene.gravity[a] * dt;
    if (dv == 0) continue;
    // Both phases' fields fall; the combined solve gives each its buoyancy.
    for (Array<double>* field : {&g.u[a], &g.ua[a]}) {
      if (field->size() == 0) continue;
      double* u = field->data();
      FLOE_FOR(sim.exec, v.count(), l, {
        if (has_low_cell(v, a, l) && !boundary_face(v, solid, a, l)) u[l] += dv;
      });
    }
  }
}

}  // namespace floe
