#include <algorithm>
#include <cstdint>
#include <vector>

#include "backend/for_each.hpp"
#include "stages/stages.hpp"
#include "kernels/extrapolate_k.hpp"

namespace floe {

namespace {
/// Layer s over every face of the extent in parallel (the GPU: one thread a
/// face). Only the faces that change are written; `w`, where given, grows
/// from the same faces as u (the same means).
void grow_layer(const Exec& ex, const GridView v, double* u, double* w, int* valid, int s) {
  int mark = 2 + s;
  Index sy = v.stride(1), sz = v.stride(2);
  FLOE_FOR(ex, v.count(), l, {
    if (l < sz || l + sz >= v.count()) return;  // keeps the neighbours in the storage
    double value, other = 0;
    if (!grown_faces(u, w, valid, l, sy, sz, mark, value, other)) return;
    int i, j, k;
    v.ijk(l, i, j, k);
    if (!v.interior(i, j, k)) return;
    u[l] = value;
    if (w) w[l] = other;
    valid[l] = mark;
  });
}

/// Where a row of x faces (fixed local j, k) has valid faces: bit b of a
/// row's mask is set when one of its faces [b w, (b + 1) w) is valid, with
/// blocks of w >= 8 faces, at most 64 to a row.
struct RowBlocks {
  int width;
  std::vector<std::uint64_t> mask;
};

RowBlocks row_blocks(const GridView& v, const int* valid) {
  int nx = v.ex[0];
  Index rows = Index(v.ex[1]) * v.ex[2];
  RowBlocks r{std::max(8, (nx + 63) / 64), std::vector<std::uint64_t>(rows)};
#pragma omp parallel for schedule(static)
  for (Index row = 0; row < rows; ++row) {
    std::uint64_t m = 0;
    for (int i = 0; i < nx; ++i)
      if (valid[row * nx + i]) m |= std::uint64_t(1) << (i / r.width);
    r.mask[row] = m;
  }
  return r;
}

/// All layers on the host, row by row: a face grows only next to a valid
/// one, so a layer visits in each row the blocks with a valid face in that
/// row or in one of its four neighbouring rows, and the blocks beside them;
/// a block where a face grew joins the row's mask. Far from the liquid and
/// the walls no face is read (the 64^3 dam break visits 46 % of the faces). The
/// same faces and values as grow_layer: each face's rule is grown_faces.
void grow_layers_by_row(const GridView& v, double* u, double* with, int* valid, int layers) {
  int nx = v.ex[0], ny = v.ex[1], nz = v.ex[2];
  Index sy = v.stride(1), sz = v.stride(2);
  RowBlocks cur = row_blocks(v, valid), next = cur;
  int w = cur.width;
  for (int s = 0; s < layers; ++s) {
    const std::vector<std::uint64_t>& m = cur.mask;
#pragma omp parallel for schedule(static)
    for (int k = 1; k < nz - 1; ++k)
      for (int j = 1; j < ny - 1; ++j) {
        Index row = Index(k) * ny + j;
        std::uint64_t near = m[row] | m[row - 1] | m[row + 1] | m[row - ny] | m[row + ny];
        std::uint64_t grew = 0;
        for (std::uint64_t todo = near | near << 1 | near >> 1; todo; todo &= todo - 1) {
          int b = __builtin_ctzll(todo);
          for (int i = std::max(b * w, 1); i < std::min((b + 1) * w, nx - 1); ++i) {
            Index l = row * nx + i;
            double value, other = 0;
            if (!grown_faces(u, with, valid, l, sy, sz, 2 + s, value, other)) continue;
            u[l] = value;
            if (with) with[l] = other;
            valid[l] = 2 + s;
            grew |= std::uint64_t(1) << b;
          }
        }
        next.mask[row] = m[row] | grew;
      }
    cur.mask = next.mask;
  }
}
}  // namespace

void extrapolate_faces(Simulation& sim, std::array<Array<double>, 3>& u,
                       std::array<Array<int>, 3>& valid, int layers,
                       std::array<Array<double>, 3>* with, bool refresh) {
  // Layers grow over the whole extent without exchanges: a value `layers` deep
  // depends only on data within `layers` faces, and owned faces are kGhost from
  // the edge, so they come out exact; one round then refreshes the ghosts of all
  // three (unless `refresh` is off), in floats (half the bytes; the owners'
  // values stay doubles, and a ghost face's is what a particle beside the box
  // samples and what the next projection's ghost faces start from:
  // runs/bench/NOTES.md, 2026-12-24).
  GridView v = sim.grid.view;
  for (int a = 0; a < 3; ++a) {
    int* ok = valid[a].data();
    // The layers' marks stay (2 + s, not set back to 1): what reads valid
    // after this tests it for nonzero, and p2g and the projection write it anew.
    double* w = with ? (*with)[a].data() : nullptr;
    if (sim.exec.on_device())
      for (int s = 0; s < layers; ++s) grow_layer(sim.exec, v, u[a].data(), w, ok, s);
    else
      grow_layers_by_row(v, u[a].data(), w, ok, layers);
  }
  // `with` (FLIP's base) is not refreshed: its ghost faces keep what this rank
  // grew there from the faces p2g's round filled and the marks the projection
  // set, as p2g's own layers are grown. g2p reads it at the particles, in owned
  // cells or a density shift past them. Sent, it was 12-13 % of the 64^3 dam
  // break's halo bytes; not sent, 1 against 2 and 4 ranks the same to the
  // digits compared (runs/bench/NOTES.md, 2026-12-25, thirty-seventh session).
  if (refresh)
    sim.halo.gather({HaloField::single(u[0]), HaloField::single(u[1]), HaloField::single(u[2])});
}

void extrapolate_velocity(Simulation& sim, double) {
  MacGrid& g = sim.grid;
  // flip.consistent_increment: FLIP's base (p2g's field, u_old) grows from the
  // faces the projection set, as the new field does, so that the increment a
  // particle gains beside the surface is the increment extrapolated, not the
  // extrapolated value less what p2g gave the air faces there (a change of
  // order w h whatever dt: a turning ball lost 0.1-0.3 % of its spin a step at
  // any step size; runs/bench/NOTES.md, 2026-12-24).
  const bool flip_base = sim.scene.flip.consistent_increment && !sim.particles.columns.affine &&
                         !g.has_air();
  extrapolate_faces(sim, g.u, g.valid, kGhost, flip_base ? &g.u_old : nullptr);
  if (g.has_air()) extrapolate_faces(sim, g.ua, g.valid_a, kGhost);
}

}  // namespace floe
