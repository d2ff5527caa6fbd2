// The level set (Alg. 1 line 5): the liquid particles' count at the cell
// centres, as a fraction of a full cell; its 1/2 contour the liquid surface.
#include "backend/for_each.hpp"
#include "kernels/scatter.hpp"
#include "stages/level_set.hpp"
#include "stages/stages.hpp"
#include "kernels/transfer_k.hpp"

namespace floe {

void splat_fraction(Simulation& sim) {
  MacGrid& g = sim.grid;
  GridView v = g.view;
  g.fraction.zero();
  double* frac = g.fraction.data();
  const ParticleView P = sim.particles.view();
  const MaterialTable mt = sim.materials;
  // Each liquid (or solid) particle spreads its share of a cell's volume over
  // the 8 nearest cell centres; a full cell holds particles_per_cell of them.
  // Air particles do not count: the level set is the liquid's.
  splat_particles(sim.exec, v, sim.particles.x,
                  FLOE_KERNEL((Index p, Splat<1, 1> & s),
                              {
                                if (mt.air[P.material[p]]) return false;
                                s.st[0] = stencil(v, P.x[p].x, P.x[p].y, P.x[p].z, 0.5, 0.5, 0.5);
                                s.val[0][0] = 1;
                                return true;
                              }),
                  SplatTarget<1, 1>{{{frac}}});
}

void normalise_fraction(Simulation& sim) {
  MacGrid& g = sim.grid;
  GridView v = g.view;
  double* frac = g.fraction.data();
  double inv_ppc = 1.0 / sim.scene.flip.particles_per_cell;
  const int* solid = g.solid.data();
  const double* fill = g.fill.data();
  // Past an open face (the only cells outside the domain that are not solid)
  // the liquid has left: air, where the pressure is 0. A closed box skips the test.
  const bool open = sim.scene.any_open();
  // Across ranks rounded to a float, so that it travels as one unchanged and
  // every rank marks a ghost cell as its owner does (one rank keeps its digits).
  const bool ranks = sim.dec.size > 1;
  FLOE_FOR(sim.exec, v.count(), l, {
    bool outside = false;
    if (open) {
      int i, j, k;
      v.ijk(l, i, j, k);
      outside = i < 0 || j < 0 || k < 0 || i >= v.n[0] || j >= v.n[1] || k >= v.n[2];
    }
    double f = solid[l] || outside ? 0.0 : frac[l] * inv_ppc / fill[l];
    frac[l] = ranks ? double(float(f)) : f;
  });
}

namespace {

/// A cell whose centre a mesh obstacle holds (open, a corner outside it) has
/// too little room for its particles to tell whether it is full: the seeds
/// and the kernel's reach there measure nothing. It takes the fraction of the
/// open cell across its most open face (the liquid's level set carried into
/// the obstacle), so a pool's floor cut by a slope is no row of air holes.
void extend_fraction_into_meshes(Simulation& sim) {
  MacGrid& g = sim.grid;
  if (g.collider.size() == 0) return;
  GridView v = g.view;
  double* frac = g.fraction.data();
  const int* solid = g.solid.data();
  const double* phi = g.collider.data();
  const double *o0 = g.open[0].data(), *o1 = g.open[1].data(), *o2 = g.open[2].data();
  FLOE_FOR(sim.exec, v.count(), l, {
    if (solid[l] || !(phi[l] < 0)) return;
    const double* open[3] = {o0, o1, o2};  // built here: the kernel captures pointers, not arrays
    int i, j, k;
    v.ijk(l, i, j, k);
    if (!v.interior(i, j, k)) return;
    double best = 0;
    Index from = -1;
    for (int a = 0; a < 3; ++a)
      for (int s = 0; s < 2; ++s) {
        Index m = s ? l + v.stride(a) : l - v.stride(a);
        double share = open[a][s ? m : l];
        if (!solid[m] && phi[m] >= 0 && share > best) best = share, from = m;
      }
    if (from >= 0) frac[l] = frac[from];
  });
}

}  // namespace

void mark_cells(Simulation& sim) {
  extend_fraction_into_meshes(sim);
  MacGrid& g = sim.grid;
  int* cell = g.cell.data();
  const int* solid = g.solid.data();
  const double* frac = g.fraction.data();
  // The liquid surface is the 1/2 contour of the fraction.
  FLOE_FOR(sim.exec, g.view.count(), l,
           { cell[l] = solid[l] ? kSolid : (frac[l] > 0.5 ? kLiquid : kAir); });
}

void build_level_set(Simulation& sim, double) {
  // The particles may lie anywhere in the extent (moved since the step's
  // migration): every ghost layer's count goes to its owner.
  splat_fraction(sim);
  sim.halo.scatter_add({HaloField::single(sim.grid.fraction)});
  normalise_fraction(sim);
  sim.halo.gather({HaloField::at_centres(HaloField::single(sim.grid.fraction))});
  mark_cells(sim);
}

void mark_level_set(Simulation& sim, double) {
  mark_cells(sim);
}

}  // namespace floe
