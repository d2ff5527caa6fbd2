// Eqs. 19-20: fluid particles next to a body lose the part of their velocity
// that points into it, and the body takes the impulse back.
#include <cmath>

#include "decomposition/migrate.hpp"
#include "stages/body_sums.hpp"
#include "backend/scan.hpp"
#include "backend/for_each.hpp"
#include "stages/stages.hpp"
#include "kernels/contact_k.hpp"
#include "kernels/body_frame_k.hpp"
#include "kernels/obstacles_k.hpp"
#include "state/make_grid.hpp"

namespace floe {

namespace {

/// Body particles (this rank's and the neighbours' ghost copies) binned by cell
/// of the local extent: the ones in cell c are slot[start[c] .. start[c + 1]);
/// a slot below n_local is a local particle, above it a ghost.
struct SolidBins {
  Array<int> start, slot;
  Index n_local = 0;
};

/// The cell of point x, clamped into the rank's extent (ghost layers included).
FLOE_HD inline Index clamped_cell(const GridView& v, const Vec3f& x) {
  int c[3] = {int(floor(x.x / v.h)), int(floor(x.y / v.h)), int(floor(x.z / v.h))};
  for (int a = 0; a < 3; ++a) {
    int lo = v.lo[a] - kGhost, hi = v.lo[a] - kGhost + v.ex[a] - 1;
    c[a] = c[a] < lo ? lo : (c[a] > hi ? hi : c[a]);
  }
  return v.idx(c[0], c[1], c[2]);
}

/// Whether particle i of the local particles P (i < nl) and then the ghosts
/// (bodies bg, materials mg) is a solid's: only solids are obstacles; an
/// immiscible liquid's particles are fluid here.
FLOE_HD inline bool solid_particle(const ParticleView& P, const int* bg, const int* mg,
                                   const MaterialTable& mt, Index nl, Index i) {
  return i < nl ? P.body[i] >= 0 && mt.solid[P.material[i]]
                : bg[i - nl] >= 0 && mt.solid[mg[i - nl]];
}

SolidBins bin_solids(Simulation& sim, ParticleSet& ghosts) {
  const Exec& ex = sim.exec;
  GridView v = sim.grid.view;
  SolidBins bins;
  bins.n_local = sim.particles.size();
  Array<int> count(ex, v.count() + 1);
  count.zero();
  int* cnt = count.data();
  const ParticleView P = sim.particles.view();
  const Vec3f* xg = ghosts.x.data();
  const int* bg = ghosts.body.data();
  const int* mg = ghosts.material.data();
  const MaterialTable mt = sim.materials;
  Index nl = bins.n_local, n = nl + ghosts.size();
  FLOE_FOR(ex, n, i, {
    if (!solid_particle(P, bg, mg, mt, nl, i)) return;
    atomic_add(cnt + clamped_cell(v, i < nl ? P.x[i] : xg[i - nl]), 1);
  });
  Index total = exclusive_scan(ex, count);
  bins.slot = Array<int>(ex, total);
  Array<int> cursor(ex, 0);
  cursor.assign(count);
  bins.start = std::move(count);
  int* cur = cursor.data();
  int* slot = bins.slot.data();
  // A loop with preprocessor lines in it: parallel_for over FLOE_LAMBDA (a
  // macro argument cannot hold them).
  parallel_for(
      ex, n, FLOE_LAMBDA(Index i) {
        if (!solid_particle(P, bg, mg, mt, nl, i)) return;
        bool local = i < nl;
        int at;
#if defined(__CUDA_ARCH__)
        at = atomicAdd(cur + clamped_cell(v, local ? P.x[i] : xg[i - nl]), 1);
#else
#pragma omp atomic capture
        at = cur[clamped_cell(v, local ? P.x[i] : xg[i - nl])]++;
#endif
        slot[at] = int(i);
      });
  return bins;
}

/// Fluid particles found inside a body's volume (the bodies' rest shapes carried
/// by their last match) go back to its surface, and lose the velocity that
/// points into it; the body takes that impulse (the position correction Sec.
/// 5.2 starts from, with Eqs. 19-20 for the velocity).
void expel_fluid(Simulation& sim, double margin, double* J) {
  Array<BodyFrame> frames = body_frames(sim);
  const BodyFrame* F = frames.data();
  int nb = int(sim.bodies.size());
  const ParticleView P = sim.particles.view();
  const MaterialTable mt = sim.materials;
  DomainBox box = domain_box(sim.scene, sim.grid);
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    if (P.body[p] >= 0 && mt.solid[P.material[p]]) return;
    for (int b = 0; b < nb; ++b) {
      if (b == P.body[p]) continue;
      const BodyFrame& f = F[b];
      double d[3] = {P.x[p].x - f.c[0], P.x[p].y - f.c[1], P.x[p].z - f.c[2]}, q[3], n[3];
      for (int r = 0; r < 3; ++r)  // rest space: q = R^T (x - c) + x_cm^0
        q[r] = f.R[r] * d[0] + f.R[3 + r] * d[1] + f.R[6 + r] * d[2] + f.rest_com[r];
      if (!push_to_surface(f, q, margin, n)) continue;
      double xn[3], nw[3];
      for (int r = 0; r < 3; ++r) {
        double qr[3] = {q[0] - f.rest_com[0], q[1] - f.rest_com[1], q[2] - f.rest_com[2]};
        xn[r] = f.c[r] + f.R[3 * r] * qr[0] + f.R[3 * r + 1] * qr[1] + f.R[3 * r + 2] * qr[2];
        nw[r] = f.R[3 * r] * n[0] + f.R[3 * r + 1] * n[1] + f.R[3 * r + 2] * n[2];
      }
      // A body beside a wall has its surface past the wall (a free particle may
      // stay past an open face).
      box.keep(xn, P.body[p] < 0);
      P.x[p] = Vec3f{float(xn[0]), float(xn[1]), float(xn[2])};
      double rel[3] = {P.v[p].x - f.v[0], P.v[p].y - f.v[1], P.v[p].z - f.v[2]};
      double vn = rel[0] * nw[0] + rel[1] * nw[1] + rel[2] * nw[2];
      if (vn < 0) {
        double m = mt.mass[P.material[p]];
        P.v[p] = Vec3f{float(P.v[p].x - vn * nw[0]), float(P.v[p].y - vn * nw[1]),
                       float(P.v[p].z - vn * nw[2])};
        double j[3] = {m * vn * nw[0], m * vn * nw[1], m * vn * nw[2]};
        atomic_add_keyed<3>(J + 3 * b, b, j);
      }
    }
  });
}

}  // namespace

void prevent_penetration(Simulation& sim, double) {
  int nb = int(sim.bodies.size());
  if (nb == 0) return;
  const Scene& s = sim.scene;
  double spacing = s.particle_spacing();
  // Contact: a fluid particle within one particle spacing of a body particle.
  ParticleSet ghosts = ghost_copies(sim.exec, sim.dec, sim.grid.view, sim.particles, s.h, true);
  SolidBins bins = bin_solids(sim, ghosts);
  GridView v = sim.grid.view;
  Array<double> impulse(sim.exec, 3 * nb);
  impulse.zero();
  double* J = impulse.data();
  const int* start = bins.start.data();
  const int* slot = bins.slot.data();
  Index nl = bins.n_local;
  const ParticleView P = sim.particles.view(), G = ghosts.view();
  const MaterialTable mt = sim.materials;
  double r2 = spacing * spacing;
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    if (P.body[p] >= 0 && mt.solid[P.material[p]]) return;
    int c[3] = {int(floor(P.x[p].x / v.h)), int(floor(P.x[p].y / v.h)), int(floor(P.x[p].z / v.h))};
    double best = r2;
    Index hit = -1;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          int i = c[0] + dx, j = c[1] + dy, k = c[2] + dz;
          if (!v.interior(i, j, k)) continue;
          Index cell = v.idx(i, j, k);
          for (int s2 = start[cell]; s2 < start[cell + 1]; ++s2) {
            Index q = slot[s2];
            const Vec3f& xs = q < nl ? P.x[q] : G.x[q - nl];
            double d2 = (P.x[p].x - xs.x) * (P.x[p].x - xs.x) +
                        (P.x[p].y - xs.y) * (P.x[p].y - xs.y) +
                        (P.x[p].z - xs.z) * (P.x[p].z - xs.z);
            if (d2 < best && d2 > 0) best = d2, hit = q;
          }
        }
    if (hit < 0) return;
    Vec3d xs(hit < nl ? P.x[hit] : G.x[hit - nl]), vs(hit < nl ? P.v[hit] : G.v[hit - nl]);
    int b = hit < nl ? P.body[hit] : G.body[hit - nl];
    Vec3d u(P.v[p]), f;
    if (!stop_penetration(Vec3d(P.x[p]), u, xs, vs, mt.mass[P.material[p]], f))
      return;  // Eqs. 19-20
    P.v[p] = u.to_float();
    double j[3] = {f.x, f.y, f.z};
    atomic_add_keyed<3>(J + 3 * b, b, j);
  });
  expel_fluid(sim, 0.5 * spacing, J);
  // The body takes the impulse the fluid lost, spread over its mass.
  std::vector<double> total = sum_over_ranks(sim, impulse), dv(3 * nb, 0.0);
  for (int b = 0; b < nb; ++b)
    for (int a = 0; a < 3; ++a)
      dv[3 * b + a] = sim.bodies[b].mass > 0 ? total[3 * b + a] / sim.bodies[b].mass : 0.0;
  add_body_velocity(sim, dv);
}

}  // namespace floe
