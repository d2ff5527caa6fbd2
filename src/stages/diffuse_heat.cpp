// Eq. 21: particle temperatures to the cells, one backward-Euler diffusion step
// on the grid (PETSc, options prefix heat_), and the change back to the
// particles, T_p += dT (Sec. 5.3), blended PIC/FLIP as Eq. 3. Each cell's heat capacity is the
// particle weight it holds, the same weights that carry the change back, so with insulated walls
// the total heat of the particles is kept to the solver's tolerance.
#include <array>
#include <stdexcept>

#include "solvers/cell_solver.hpp"
#include "kernels/heat_k.hpp"
#include "kernels/scatter.hpp"
#include "backend/for_each.hpp"
#include "stages/stages.hpp"
#include "kernels/faces_k.hpp"
#include "kernels/transfer_k.hpp"

namespace floe {

namespace {

constexpr int kMaxSources = 8;
struct SourceList {
  int n;
  int kind[kMaxSources];
  double lo[kMaxSources][3], hi[kMaxSources][3], center[kMaxSources][3], radius[kMaxSources];
  double temperature[kMaxSources];
  /// The fixed temperature at point p, or false when no source holds it.
  FLOE_HD bool at(const double p[3], double& t) const {
    for (int s = 0; s < n; ++s) {
      bool in = true;
      if (kind[s] == 0) {
        for (int a = 0; a < 3; ++a) in = in && p[a] >= lo[s][a] && p[a] <= hi[s][a];
      } else {
        double d2 = 0;
        for (int a = 0; a < 3; ++a) d2 += (p[a] - center[s][a]) * (p[a] - center[s][a]);
        in = d2 <= radius[s] * radius[s];
      }
      if (in) {
        t = temperature[s];
        return true;
      }
    }
    return false;
  }
};

SourceList source_list(const Scene& scene) {
  SourceList l{};
  if (scene.heat.sources.size() > size_t(kMaxSources))
    throw std::runtime_error("at most 8 heat sources");
  l.n = int(scene.heat.sources.size());
  for (int s = 0; s < l.n; ++s) {
    const HeatSource& h = scene.heat.sources[s];
    if (h.shape.kind != ShapeKind::box && h.shape.kind != ShapeKind::sphere)
      throw std::runtime_error("heat sources are boxes or spheres");
    l.kind[s] = h.shape.kind == ShapeKind::box ? 0 : 1;
    for (int a = 0; a < 3; ++a)
      l.lo[s][a] = h.shape.lo[a], l.hi[s][a] = h.shape.hi[a], l.center[s][a] = h.shape.center[a];
    l.radius[s] = h.shape.radius;
    l.temperature[s] = h.temperature;
  }
  return l;
}

/// Per cell: heat capacity m (particle weight / ppc), temperature T and diffusivity b.
struct CellHeat {
  Array<double> m, T, b;
};

CellHeat particles_to_cells(Simulation& sim) {
  const Exec& ex = sim.exec;
  GridView v = sim.grid.view;
  CellHeat c{Array<double>(ex, v.count()), Array<double>(ex, v.count()),
             Array<double>(ex, v.count())};
  c.m.zero(), c.T.zero(), c.b.zero();
  double *m = c.m.data(), *T = c.T.data(), *b = c.b.data();
  const ParticleView P = sim.particles.view();
  const MaterialTable mt = sim.materials;
  splat_particles(
      ex, v, sim.particles.x,
      FLOE_LAMBDA(Index p, Splat<1, 3> & s) {
        s.st[0] = stencil(v, P.x[p].x, P.x[p].y, P.x[p].z, 0.5, 0.5, 0.5);
        s.val[0][0] = P.temperature[p];
        s.val[0][1] = 1;
        s.val[0][2] = mt.diffusivity[P.material[p]];
        return true;
      },
      SplatTarget<1, 3>{{{T, m, b}}});
  sim.halo.scatter_add({c.m, c.T, c.b});
  double inv_ppc = 1.0 / sim.scene.flip.particles_per_cell;
  FLOE_FOR(ex, v.count(), l, {
    double w = m[l];
    T[l] = w > 0 ? T[l] / w : 0.0;
    b[l] = w > 0 ? b[l] / w : 0.0;
    m[l] = w * inv_ppc;
  });
  sim.halo.gather({c.m, c.T, c.b});
  return c;
}
/// The Eq. 21 system on this rank's cells: each cell's kind (an unknown where it
/// holds particles, held in a source, or out of the system), a held cell's
/// temperature, and the rows' diagonal and right-hand side; the faces'
/// conductances go to the grid's coef fields.
struct HeatSystem {
  Array<int> kind;
  Array<double> fixed, diag, rhs;
};

/// Cells: unknown (holds particles), held (in a source), or out of the system.
void mark_heat_cells(Simulation& sim, const CellHeat& c, HeatSystem& h) {
  GridView v = sim.grid.view;
  SourceList src = source_list(sim.scene);
  int* K = h.kind.data();
  double* F = h.fixed.data();
  const double* m = c.m.data();
  const int* solid = sim.grid.solid.data();
  FLOE_FOR(sim.exec, v.count(), l, {
    int i, j, k;
    v.ijk(l, i, j, k);
    double p[3] = {(i + 0.5) * v.h, (j + 0.5) * v.h, (k + 0.5) * v.h}, t = 0;
    bool is_fixed = !solid[l] && src.at(p, t);
    F[l] = is_fixed ? t : 0.0;
    K[l] = is_fixed ? kHeldCell : (m[l] > 0 && !solid[l] ? kLiquid : kAir);
  });
}

/// Faces: conductance dt b_f / h^2 with the mean diffusivity of the two cells.
void heat_faces(Simulation& sim, const CellHeat& c, const HeatSystem& h, double dt) {
  GridView v = sim.grid.view;
  const int* K = h.kind.data();
  const double* b = c.b.data();
  double *k0 = sim.grid.coef[0].data(), *k1 = sim.grid.coef[1].data(),
         *k2 = sim.grid.coef[2].data();
  double scale = dt / (v.h * v.h);
  FLOE_FOR(sim.exec, v.count(), l, {
    double* kf[3] = {k0, k1, k2};
    for (int a = 0; a < 3; ++a) {
      // o exists only where l has a low cell (the first layer has none).
      Index o = l - v.stride(a);
      if (!(has_low_cell(v, a, l) && K[l] != kAir && K[o] != kAir)) {
        kf[a][l] = 0.0;
        continue;
      }
      kf[a][l] = scale * face_diffusivity(K[l], K[o], b[l], b[o]);
    }
  });
}

/// The rows of Eq. 21 (heat_row); cells out of the system get the identity.
void heat_rows(Simulation& sim, const CellHeat& c, HeatSystem& h) {
  GridView v = sim.grid.view;
  const int* K = h.kind.data();
  const double *F = h.fixed.data(), *m = c.m.data(), *T = c.T.data();
  double *D = h.diag.data(), *B = h.rhs.data();
  const double *k0 = sim.grid.coef[0].data(), *k1 = sim.grid.coef[1].data(),
               *k2 = sim.grid.coef[2].data();
  FLOE_FOR(sim.exec, v.count(), l, {
    int i, j, k;
    v.ijk(l, i, j, k);
    if (K[l] != kLiquid || !v.interior(i, j, k)) {
      D[l] = 1, B[l] = 0;
      return;
    }
    const double* kf[3] = {k0, k1, k2};
    heat_row(v, K, kf, F, m[l], T[l], l, D[l], B[l]);  // Eq. 21
  });
}

/// The new cell temperatures (the heat solver, PETSc), ghost cells filled.
Array<double> solve_heat(Simulation& sim, const CellHeat& c, const HeatSystem& h) {
  MacGrid& g = sim.grid;
  std::vector<int> hk = h.kind.to_host();
  std::vector<double> hT = c.T.to_host();
  std::array<std::vector<double>, 3> hc = {g.coef[0].to_host(), g.coef[1].to_host(),
                                           g.coef[2].to_host()};
  SolveReport r = sim.heat->solve(g.view, hk, h.diag.to_host(), hc, h.rhs.to_host(), hT);
  if (!r.converged)
    throw std::runtime_error("heat solve did not converge at step " + std::to_string(sim.step + 1) +
                             " (" + r.reason + ")");
  Array<double> Tn(sim.exec, 0);
  Tn.from_host(hT);
  sim.halo.gather({Tn});
  return Tn;
}

/// dT on the cells (source cells pull their particles to the source
/// temperature), then T_p + dT (Sec. 5.3) blended with the new grid
/// temperature as Eq. 3 blends velocities, so a particle's offset from its
/// neighbours (a sharp initial front) fades instead of staying forever. Both
/// parts carry the same total heat: sum_p w_pc T_p = W_c T_c, so the blend
/// keeps it. The grid temperature stays for probes and frames.
void heat_to_particles(Simulation& sim, const CellHeat& c, HeatSystem& h, const Array<double>& Tn) {
  MacGrid& g = sim.grid;
  GridView v = g.view;
  Index n = v.count();
  const int* K = h.kind.data();
  const double *F = h.fixed.data(), *m = c.m.data(), *T = c.T.data(), *tn = Tn.data();
  double* dT = h.diag.data();  // the rows are solved: their storage is free
  double* Tgrid = h.rhs.data();
  FLOE_FOR(sim.exec, n, l, {
    dT[l] = K[l] == kLiquid ? tn[l] - T[l] : (K[l] == kHeldCell && m[l] > 0 ? F[l] - T[l] : 0.0);
    Tgrid[l] = T[l] + dT[l];
  });
  if (g.temperature.size() != n) g.temperature = Array<double>(sim.exec, n);
  g.temperature.assign(h.rhs);
  const ParticleView P = sim.particles.view();
  double a = sim.scene.flip.ratio;
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    Stencil st = stencil(v, P.x[p].x, P.x[p].y, P.x[p].z, 0.5, 0.5, 0.5);
    P.temperature[p] = float(blended_temperature(P.temperature[p], interpolate(v, st, dT),
                                                 interpolate(v, st, Tgrid), a));
  });
}

}  // namespace

void diffuse_heat(Simulation& sim, double dt) {
  CellHeat c = particles_to_cells(sim);
  Index n = sim.grid.view.count();
  HeatSystem h{Array<int>(sim.exec, n), Array<double>(sim.exec, n), Array<double>(sim.exec, n),
               Array<double>(sim.exec, n)};
  mark_heat_cells(sim, c, h);
  heat_faces(sim, c, h, dt);
  heat_rows(sim, c, h);
  heat_to_particles(sim, c, h, solve_heat(sim, c, h));
}

}  // namespace floe
