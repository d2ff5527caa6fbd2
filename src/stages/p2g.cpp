#include "backend/for_each.hpp"
#include "kernels/scatter.hpp"
#include "stages/level_set.hpp"
#include "stages/stages.hpp"
#include "kernels/faces_k.hpp"
#include "kernels/transfer_k.hpp"

namespace floe {

namespace {
/// The one density of every material but the air, or 0 when they differ.
double single_density(const Scene& s) {
  double rho = 0;
  for (int m = 0; m < int(s.materials.size()); ++m) {
    if (m == s.air) continue;
    if (rho > 0 && s.materials[m].density != rho) return 0;
    rho = s.materials[m].density;
  }
  return rho;
}

/// u = momentum / mass where a particle reached the face; walls zero, or a
/// moving obstacle's velocity (`wall`, null where none moves). With a
/// `coef` (the liquid field), the face density is mass / count and coef =
/// rho_ref / rho enters the pressure solve; when every particle has the same
/// `density` (> 0), coef is that ratio and the count was not gathered.
void normalise_faces(const Exec& ex, const MacGrid& g, int a, double* u, const double* w,
                     double* coef, int* valid, double rho_ref, double density, bool separate) {
  GridView v = g.view;
  const int* solid = g.solid.data();
  const double* wall = g.wall_u[a].size() > 0 ? g.wall_u[a].data() : nullptr;
  FLOE_FOR(ex, v.count(), l, {
    bool low = has_low_cell(v, a, l);
    if (!low || boundary_face(v, solid, a, l)) {
      double at_wall = wall && low ? wall[l] : 0.0;
      // With bodies: where the particles leave the wall, their velocity, which
      // the projection keeps where a body's particles gave it (hold_liquid).
      double mine = low && separate && w[l] > 0 ? u[l] / w[l] : at_wall;
      u[l] = low && separate && leaves_wall(v, solid, a, l, mine, at_wall) ? mine : at_wall;
      valid[l] = low;            // past the extent no value; a wall's
      if (coef) coef[l] = 0;     // neither takes part in the solve
    } else {
      bool ok = w[l] > 0 && !buried_face(v, solid, a, l);
      u[l] = ok ? u[l] / w[l] : 0.0;
      if (coef && density > 0) coef[l] = ok ? rho_ref / density : 1.0;
      if (coef && density <= 0) coef[l] = ok && coef[l] > 0 ? rho_ref * coef[l] / w[l] : 1.0;
      valid[l] = ok;
    }
  });
}

/// coef = rho_ref / density over the whole extent from `valid` (as
/// normalise_faces writes it with one density): what the faces' marks say,
/// so the ghost faces' come from the gathered marks instead of a round of
/// their own.
void coef_from_valid(const Exec& ex, const MacGrid& g, int a, double* coef, const int* valid,
                     double c) {
  GridView v = g.view;
  const int* solid = g.solid.data();
  FLOE_FOR(ex, v.count(), l, {
    bool wall = !has_low_cell(v, a, l) || boundary_face(v, solid, a, l);
    coef[l] = wall ? 0.0 : (valid[l] ? c : 1.0);
  });
}

/// The splat's targets: field f of face grid a is the a-th array of the f-th
/// argument; the first A take an affine value (APIC).
template <int A, class... Fields>
SplatTarget<3, sizeof...(Fields), A> face_targets(Fields&... fields) {
  SplatTarget<3, sizeof...(Fields), A> t;
  for (int a = 0; a < 3; ++a) {
    double* c[] = {fields[a].data()...};
    for (int f = 0; f < int(sizeof...(Fields)); ++f) t.c[a][f] = c[f];
  }
  return t;
}

/// Splats the momentum and mass of one phase's particles (air or not) to the
/// face grids: rho v into fields[a][0], rho into fields[a][1] and, with F = 3,
/// 1 into fields[a][2] (the count). With A = 1 (APIC) the momentum is affine:
/// rho (v_a + c_a . (x_i - x_p)) at face i (Jiang et al. 2015, Eq. 8 on the MAC
/// grid), which keeps the particles' angular momentum through the transfer.
template <int F, int A>
void splat_phase(Simulation& sim, bool air, SplatTarget<3, F, A> fields) {
  GridView v = sim.grid.view;
  const ParticleView P = sim.particles.view();
  const MaterialTable mt = sim.materials;
  splat_particles(
      sim.exec, v, sim.particles.x,
      FLOE_KERNEL((Index p, Splat<3, F, A> & s), {
        if ((mt.air[P.material[p]] != 0) != air) return false;
        double rho = mt.density[P.material[p]];
        double vp[3] = {P.v[p].x, P.v[p].y, P.v[p].z};
        face_stencils(v, P.x[p].x, P.x[p].y, P.x[p].z, s.st);
        for (int a = 0; a < 3; ++a) {
          s.val[a][0] = rho * vp[a];
          s.val[a][1] = rho;
          if (F > 2) s.val[a][F - 1] = 1;
          if (A > 0) {
            const Vec3f c = P.c[a][p];
            s.slope[a][0][0] = rho * c.x, s.slope[a][0][1] = rho * c.y, s.slope[a][0][2] = rho * c.z;
          }
        }
        return true;
      }),
      fields);
}

/// One phase's splat, with the affine momentum when the particles carry it.
template <class... Fields>
void splat_phase_of(Simulation& sim, bool air, Fields&... fields) {
  if (sim.particles.columns.affine)
    splat_phase(sim, air, face_targets<1>(fields...));
  else
    splat_phase(sim, air, face_targets<0>(fields...));
}
}  // namespace

void p2g(Simulation& sim, double) {
  MacGrid& g = sim.grid;
  // Mass-weighted: momentum rho v, mass rho and plain weight per face. With
  // one density everywhere (most liquid scenes) mass is rho times the count,
  // so the count is not splatted (a third of p2g's adds), and coef, which
  // normalise_faces then writes everywhere, is not cleared.
  double density = single_density(sim.scene);
  for (int a = 0; a < 3; ++a) {
    g.u[a].zero();
    g.weight[a].zero();
    if (density <= 0) g.coef[a].zero();
  }
  if (density > 0)
    splat_phase_of(sim, false, g.u, g.weight);
  else
    splat_phase_of(sim, false, g.u, g.weight, g.coef);
  // The level set's fraction from the same particles (mark_level_set marks
  // the cells after apply_forces), moved in the faces' rounds.
  splat_fraction(sim);
  double rho_ref = sim.materials.reference;
  // One round in, one round out: the sums of all three axes, then what the
  // normalisation made of them. The particles lie in owned cells here (they
  // migrated at the step's start), so their splats reach one ghost layer. The
  // neighbours' shares of the sums travel as floats (half the bytes; the marks
  // follow from the owner's sums, so every rank sees the same; runs/bench/NOTES.md,
  // "Sums and the fraction as floats").
  using F = HaloField;
  if (density > 0)
    sim.halo.scatter_add_near({F::single(g.u[0]), F::single(g.u[1]), F::single(g.u[2]),
                               F::single(g.weight[0]), F::single(g.weight[1]),
                               F::single(g.weight[2]), F::single(g.fraction)});
  else
    sim.halo.scatter_add_near({F::single(g.u[0]), F::single(g.u[1]), F::single(g.u[2]),
                               F::single(g.weight[0]), F::single(g.weight[1]),
                               F::single(g.weight[2]), F::single(g.coef[0]),
                               F::single(g.coef[1]), F::single(g.coef[2]), F::single(g.fraction)});
  for (int a = 0; a < 3; ++a)
    normalise_faces(sim.exec, g, a, g.u[a].data(), g.weight[a].data(), g.coef[a].data(),
                    g.valid[a].data(), rho_ref, density, !sim.scene.bodies.empty() && !g.has_air());
  normalise_fraction(sim);
  // The faces' marks travel as bytes; with one density coef follows from them.
  // The velocities go as floats, with one density or several: what they move
  // is far inside what the solver's tolerance does (runs/bench/NOTES.md,
  // 2026-12-24).
  // The fraction goes as a float too: normalise_fraction rounded it to one.
  const HaloField fraction = F::at_centres(F::single(g.fraction));
  if (density > 0) {
    sim.halo.gather({F::single(g.u[0]), F::single(g.u[1]), F::single(g.u[2]), F::marks(g.valid[0]),
                     F::marks(g.valid[1]), F::marks(g.valid[2]), fraction});
    for (int a = 0; a < 3; ++a)
      coef_from_valid(sim.exec, g, a, g.coef[a].data(), g.valid[a].data(), rho_ref / density);
  } else {
    sim.halo.gather({g.coef[0], g.coef[1], g.coef[2], F::single(g.u[0]), F::single(g.u[1]),
                     F::single(g.u[2]), F::marks(g.valid[0]), F::marks(g.valid[1]),
                     F::marks(g.valid[2]), fraction});
  }
  // No round after the layers grow: each rank grows them over its ghost faces
  // too, from the faces the gather above filled. What reads a ghost face before
  // extrapolate_velocity's round (g2p's FLIP base beside the box, the
  // projection's faces past it) finds there what the owner grew, but where the
  // nearest liquid lies past the layers held: the same to the bit on 44 of the
  // 45 runs of runs/bench/same_results.sh (15 scenes, 2, 4 and 8 ranks), the
  // pushed block on 8 ranks 3e-8 m/s apart after 6 steps; a round fewer and
  // 0.34 of 3.11 MB a step fewer on the 64^3 dam break's 2 x 2 x 2
  // (runs/bench/NOTES.md, "Sums and the fraction as floats").
  extrapolate_faces(sim, g.u, g.valid, kGhost, nullptr, false);
  for (int a = 0; a < 3; ++a) g.u_old[a].assign(g.u[a]);
}

void p2g_air(Simulation& sim, double) {
  MacGrid& g = sim.grid;
  for (int a = 0; a < 3; ++a) g.ua[a].zero(), g.mix[a].zero();
  // The air's mass goes to `mix` until the solve needs it for its coefficients.
  splat_phase_of(sim, true, g.ua, g.mix);
  using F = HaloField;  // the neighbours' shares as floats, as the liquid's (p2g)
  sim.halo.scatter_add_near({F::single(g.ua[0]), F::single(g.ua[1]), F::single(g.ua[2]),
                             F::single(g.mix[0]), F::single(g.mix[1]), F::single(g.mix[2])});
  for (int a = 0; a < 3; ++a)
    normalise_faces(sim.exec, g, a, g.ua[a].data(), g.mix[a].data(), nullptr, g.valid_a[a].data(),
                    0, 0, false);
  sim.halo.gather({F::single(g.ua[0]), F::single(g.ua[1]), F::single(g.ua[2]),
                   F::marks(g.valid_a[0]), F::marks(g.valid_a[1]), F::marks(g.valid_a[2])});
  extrapolate_faces(sim, g.ua, g.valid_a, kGhost, nullptr, false);  // no round, as the liquid's
  for (int a = 0; a < 3; ++a) g.ua_old[a].assign(g.ua[a]);
}

}  // namespace floe
