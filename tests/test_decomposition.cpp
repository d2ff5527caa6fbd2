// Decomposition: the halo round trip and particle migration, at any rank count.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "decomposition/halo.hpp"
#include "decomposition/migrate.hpp"
#include "setup/make_simulation.hpp"
#include "stages/stages.hpp"
#include "helpers.hpp"
#include "state/make_grid.hpp"

namespace {

/// The domain every halo test cuts: odd and even sizes.
const floe::Int3 kCells{13, 9, 8};

double field_value(int i, int j, int k) {
  return 1 + i + 100.0 * j + 10000.0 * k;
}

/// Cut planes as uneven as the halo allows: the first box on each cut axis
/// kGhost + 1 cells thick (cuts that follow the work come out so).
floe::Cuts uneven_cuts(const floe::Int3& dims) {
  floe::Cuts c;
  for (int a = 0; a < 3; ++a) {
    if (dims[a] == 1) c[a] = {kCells[a]};
    else c[a] = {floe::kGhost + 1, kCells[a] - floe::kGhost - 1};
  }
  return c;
}

struct HaloFixture {
  explicit HaloFixture(const floe::Int3& dims = {0, 0, 0}, bool uneven = false)
      : dec(uneven ? floe::decompose(MPI_COMM_WORLD, kCells, dims, uneven_cuts(dims))
                   : floe::decompose(MPI_COMM_WORLD, kCells, dims, floe::kGhost + 1)),
        v(floe::view_of(dec, 0.1)),
        halo(ex, dec, v) {}
  floe::Exec ex = floe::test::backend();
  floe::Decomposition dec;
  floe::GridView v;
  floe::Halo halo;
};

/// Every rank grid of the run's rank count (13 x 9 x 8 cells, 4 a rank at
/// least): 2 ranks cut x, y or z; 4 ranks 2 x 2 x 1, 2 x 1 x 2 and 1 x 2 x 2;
/// 8 ranks 2 x 2 x 2.
std::vector<floe::Int3> rank_grids() {
  std::vector<floe::Int3> out;
  int n = floe::test::world_size();
  for (int px = 1; px <= n; ++px)
    for (int py = 1; px * py <= n; ++py)
      if (n % (px * py) == 0) {
        floe::Int3 d{px, py, n / (px * py)};
        if (kCells[0] / d[0] >= 4 && kCells[1] / d[1] >= 4 && kCells[2] / d[2] >= 4)
          out.push_back(d);
      }
  return out;
}

std::string grid_name(const floe::Int3& d) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

/// A field holding field_value on the owned cells (times `scale`) and -1 elsewhere.
template <class T>
floe::Array<T> owned_field(const HaloFixture& f, double scale) {
  std::vector<T> h(f.v.count(), T(-1));
  for (floe::Index l = 0; l < f.v.count(); ++l) {
    int i, j, k;
    f.v.ijk(l, i, j, k);
    if (f.v.owned(i, j, k)) h[l] = T(scale * field_value(i, j, k));
  }
  floe::Array<T> a(f.ex, 0);
  a.from_host(h);
  return a;
}

/// Cells of the domain within `depth` of this rank's box (depth along at most
/// `axes` axes at once: 1 for the face layer) that do not hold what
/// `expect(i, j, k, ghost)` says, owned or ghost (wrong_ghosts: scale * field_value).
template <class T, class Expect>
long wrong_cells(const HaloFixture& f, const floe::Array<T>& a, Expect expect, int depth, int axes) {
  std::vector<T> h = a.to_host();
  long bad = 0;
  for (floe::Index l = 0; l < f.v.count(); ++l) {
    int i, j, k, c[3];
    f.v.ijk(l, i, j, k);
    c[0] = i, c[1] = j, c[2] = k;
    int out = 0;
    bool inside = true, near = true;
    for (int d = 0; d < 3; ++d) {
      inside = inside && c[d] >= 0 && c[d] < kCells[d];
      int off = c[d] < f.v.lo[d] ? f.v.lo[d] - c[d] : (c[d] >= f.v.hi[d] ? c[d] - f.v.hi[d] + 1 : 0);
      near = near && off <= depth;
      out += off > 0;
    }
    if (!inside || !near || out > axes) continue;  // outside the domain nobody owns the cell
    if (h[l] != expect(i, j, k, out > 0)) ++bad;
  }
  return bad;
}

template <class T>
long wrong_ghosts(const HaloFixture& f, const floe::Array<T>& a, double scale, int depth, int axes) {
  return wrong_cells(
      f, a, [&](int i, int j, int k, bool) { return T(scale * field_value(i, j, k)); }, depth,
      axes);
}

/// For each owned cell (by storage index; 0 elsewhere), how many ranks' boxes
/// reach it when grown `below` cells down and `above` cells past their last one.
std::vector<int> ranks_reaching(const HaloFixture& f, int below, int above) {
  std::vector<int> lo(3 * f.dec.size), hi(3 * f.dec.size), cover(f.v.count(), 0);
  MPI_Allgather(f.v.lo, 3, MPI_INT, lo.data(), 3, MPI_INT, MPI_COMM_WORLD);
  MPI_Allgather(f.v.hi, 3, MPI_INT, hi.data(), 3, MPI_INT, MPI_COMM_WORLD);
  for (int k = f.v.lo[2]; k < f.v.hi[2]; ++k)
    for (int j = f.v.lo[1]; j < f.v.hi[1]; ++j)
      for (int i = f.v.lo[0]; i < f.v.hi[0]; ++i) {
        int c[3] = {i, j, k}, n = 0;
        for (int r = 0; r < f.dec.size; ++r) {
          bool in = true;
          for (int a = 0; a < 3; ++a)
            in = in && c[a] >= lo[3 * r + a] - below && c[a] < hi[3 * r + a] + above;
          n += in;
        }
        cover[f.v.idx(i, j, k)] = n;
      }
  return cover;
}

/// The ways a round goes: 0 direct (MPI reads device memory), 1 staged through
/// copies, 2 staged and mapped, 3 and 4 those two signalled through pinned
/// numbers instead of a synchronize (the device only).
constexpr int kPaths = 5;

/// Puts f's halo on `path`; false where this build and backend do not take it.
bool take_path(HaloFixture& f, int path) {
  const bool staged = path > 0, triggered = path > 2;
  // Device memory goes to MPI directly only where MPI is CUDA-aware.
  if (!staged && f.ex.on_device() && !floe::mpi_takes_device_memory()) return false;
  if (triggered && !f.ex.on_device()) return false;
  f.halo.set_staged(staged);
  f.halo.set_mapped_bytes(path == 2 || path == 4 ? floe::Index(1) << 40 : 0);
  f.halo.set_triggered(triggered);
  return true;
}

std::string path_name(int path) {
  static const char* names[kPaths] = {" direct", " staged", " mapped", " staged, triggered",
                                      " mapped, triggered"};
  return names[path];
}

}  // namespace

TEST(Halo, GatherFillsGhostsWithOwnersValues) {
  FLOE_REQUIRE_BACKEND();
  for (const floe::Int3& dims : rank_grids())
  for (bool uneven : {false, true}) {
    if (uneven && std::max({dims[0], dims[1], dims[2]}) > 2) continue;
    HaloFixture f(dims, uneven);
    floe::Array<double> a = owned_field<double>(f, 1.0);
    f.halo.gather({a});
    EXPECT_EQ(wrong_ghosts(f, a, 1.0, floe::kGhost, 3), 0) << grid_name(dims) << (uneven ? " uneven" : "");
  }
}

TEST(Halo, OneRoundMovesEveryFieldToEdgesAndCornersOnEveryPath) {
  FLOE_REQUIRE_BACKEND();
  // Three fields of two element sizes in one round, staged through host memory
  // and handed to MPI directly: the same ghosts, edges and corners included.
  for (const floe::Int3& dims : rank_grids())
    for (int path = 0; path < kPaths; ++path) {
      HaloFixture f(dims);
      if (!take_path(f, path)) continue;
      floe::Array<double> a = owned_field<double>(f, 1.0), b = owned_field<double>(f, -2.0);
      floe::Array<int> c = owned_field<int>(f, 3.0);
      f.halo.gather({a, c, b});
      std::string what = grid_name(dims) + path_name(path);
      EXPECT_EQ(wrong_ghosts(f, a, 1.0, floe::kGhost, 3), 0) << what;
      EXPECT_EQ(wrong_ghosts(f, b, -2.0, floe::kGhost, 3), 0) << what;
      EXPECT_EQ(wrong_ghosts(f, c, 3.0, floe::kGhost, 3), 0) << what;
    }
}

TEST(Halo, KeptLayoutsFollowFieldsThatMoveOrComeInAnotherOrder) {
  FLOE_REQUIRE_BACKEND();
  // One halo, many rounds: the same fields again, in another order, a field
  // reallocated (a new address), and more field sets than the halo keeps.
  for (const floe::Int3& dims : rank_grids()) {
    HaloFixture f(dims);
    std::string what = grid_name(dims);
    floe::Array<double> a = owned_field<double>(f, 1.0), b = owned_field<double>(f, -2.0);
    f.halo.gather({a, b});
    f.halo.gather({b, a});
    EXPECT_EQ(wrong_ghosts(f, a, 1.0, floe::kGhost, 3), 0) << what;
    EXPECT_EQ(wrong_ghosts(f, b, -2.0, floe::kGhost, 3), 0) << what;
    std::vector<floe::Array<double>> many;
    for (int n = 0; n < 40; ++n) {
      many.push_back(owned_field<double>(f, 1.0 + n));
      f.halo.gather({many.back()});
      f.halo.gather_faces({many.back()});
    }
    for (int n = 0; n < 40; ++n) EXPECT_EQ(wrong_ghosts(f, many[n], 1.0 + n, floe::kGhost, 3), 0);
    a = owned_field<double>(f, 5.0);  // the old address may come back for another field
    f.halo.gather({a, b});
    EXPECT_EQ(wrong_ghosts(f, a, 5.0, floe::kGhost, 3), 0) << what << " reallocated";
  }
}

TEST(Halo, FaceRoundFillsTheLayerASevenPointStencilReads) {
  FLOE_REQUIRE_BACKEND();
  for (const floe::Int3& dims : rank_grids()) {
    HaloFixture f(dims);
    floe::Array<double> a = owned_field<double>(f, 1.0);
    f.halo.gather_faces({a});
    EXPECT_EQ(wrong_ghosts(f, a, 1.0, 1, 1), 0) << grid_name(dims);
  }
}

TEST(Halo, FaceRoundMovesTheLayerOnEveryPathWholeOrInTwoHalves) {
  FLOE_REQUIRE_BACKEND();
  // Boxes of odd and even sizes and origins (13 x 9 x 8 cells, even and uneven
  // cuts); the round in one call and started, then finished.
  for (const floe::Int3& dims : rank_grids())
    for (bool uneven : {false, true})
      for (int path = 0; path < kPaths; ++path) {
        if (uneven && std::max({dims[0], dims[1], dims[2]}) > 2) continue;
        HaloFixture f(dims, uneven);
        if (!take_path(f, path)) continue;
        floe::Array<double> a = owned_field<double>(f, 1.0), b = owned_field<double>(f, 2.0);
        f.halo.gather_faces({a});
        f.halo.start_faces({b});
        f.halo.finish();
        std::string what = grid_name(dims) + (uneven ? " uneven" : "") + path_name(path);
        EXPECT_EQ(wrong_ghosts(f, a, 1.0, 1, 1), 0) << what;
        EXPECT_EQ(wrong_ghosts(f, b, 2.0, 1, 1), 0) << what << ", in two halves";
      }
}

TEST(Halo, NarrowedFieldsArriveAsMarksAndFloatsOnEveryPath) {
  FLOE_REQUIRE_BACKEND();
  // Marks travel as bytes and come back the same ints; a double sent single
  // arrives rounded to the nearest float (the owner's value stays exact), in
  // the deep round and in a face round, beside a double that does not.
  const double scale = 1 + 1e-9;  // no owned value is a float
  auto mark = [](int i, int j, int k) { return int(field_value(i, j, k)) % 251; };
  auto exact = [&](int i, int j, int k, bool) { return scale * field_value(i, j, k); };
  auto rounded = [&](int i, int j, int k, bool ghost) {
    double x = scale * field_value(i, j, k);
    return ghost ? double(float(x)) : x;
  };
  for (const floe::Int3& dims : rank_grids())
    for (int path = 0; path < kPaths; ++path) {
      HaloFixture f(dims);
      if (!take_path(f, path)) continue;
      std::vector<int> hm(f.v.count(), -1);
      for (floe::Index l = 0; l < f.v.count(); ++l) {
        int i, j, k;
        f.v.ijk(l, i, j, k);
        if (f.v.owned(i, j, k)) hm[l] = mark(i, j, k);
      }
      floe::Array<int> m(f.ex, 0);
      m.from_host(hm);
      floe::Array<double> s = owned_field<double>(f, scale), d = owned_field<double>(f, scale);
      f.halo.gather({floe::HaloField::marks(m), floe::HaloField::single(s), d});
      std::string what = grid_name(dims) + path_name(path);
      EXPECT_EQ(wrong_cells(f, m, [&](int i, int j, int k, bool) { return mark(i, j, k); },
                            floe::kGhost, 3),
                0)
          << what;
      EXPECT_EQ(wrong_cells(f, s, rounded, floe::kGhost, 3), 0) << what;
      EXPECT_EQ(wrong_cells(f, d, exact, floe::kGhost, 3), 0) << what;
      floe::Array<double> c = owned_field<double>(f, scale);
      f.halo.gather_faces({floe::HaloField::single(c)});
      EXPECT_EQ(wrong_cells(f, c, rounded, 1, 1), 0) << what << ", face round";
    }
}

TEST(Halo, FaceRoundOfACoarseLevelFillsItsOneGhostLayer) {
  FLOE_REQUIRE_BACKEND();
  // A storage of one ghost layer whose local indices start at 0 (the solver's
  // coarse levels), boxes at even and odd origins.
  for (const floe::Int3& dims : rank_grids())
    for (bool uneven : {false, true}) {
      if (uneven && std::max({dims[0], dims[1], dims[2]}) > 2) continue;
      HaloFixture f(dims, uneven);
      floe::GridView lv{};
      int n[3];
      for (int a = 0; a < 3; ++a)
        n[a] = f.v.hi[a] - f.v.lo[a], lv.hi[a] = n[a], lv.ex[a] = n[a] + 2;
      floe::Halo h = floe::Halo::faces(f.ex, f.dec, lv, 1);
      auto global = [&](floe::Index l, int g[3]) {
        floe::Index s[3] = {l % lv.ex[0], (l / lv.ex[0]) % lv.ex[1], l / (lv.ex[0] * lv.ex[1])};
        int outside = 0;
        for (int a = 0; a < 3; ++a) {
          g[a] = f.v.lo[a] + int(s[a]) - 1;
          outside += s[a] < 1 || s[a] > n[a];
        }
        return outside;
      };
      // Each rank's own mark in the cells it does not own: a round that moved a
      // cell past a row's end, or an edge's, would bring another's.
      const double mark = -1.0 - f.dec.rank;
      std::vector<double> init(size_t(lv.ex[0]) * lv.ex[1] * lv.ex[2], mark);
      for (floe::Index l = 0; l < floe::Index(init.size()); ++l) {
        int g[3];
        if (global(l, g) == 0) init[l] = field_value(g[0], g[1], g[2]);
      }
      floe::Array<double> a(f.ex, 0);
      a.from_host(init);
      h.gather_faces({a});
      std::vector<double> got = a.to_host();
      long bad = 0, moved = 0;
      for (floe::Index l = 0; l < floe::Index(got.size()); ++l) {
        int g[3];
        int outside = global(l, g);
        bool in_domain = true;
        for (int a = 0; a < 3; ++a) in_domain = in_domain && g[a] >= 0 && g[a] < kCells[a];
        bool want = outside == 0 || (outside == 1 && in_domain);
        if (outside == 1 && want) ++moved;
        if (got[l] != (want ? field_value(g[0], g[1], g[2]) : mark)) ++bad;
      }
      std::string what = grid_name(dims) + (uneven ? " uneven" : "");
      EXPECT_EQ(bad, 0) << what;
      if (f.dec.size > 1) EXPECT_GT(moved, 0) << what;
    }
}

TEST(Halo, ScatterAddSumsEveryRanksContribution) {
  FLOE_REQUIRE_BACKEND();
  for (const floe::Int3& dims : rank_grids())
  for (bool uneven : {false, true})
  for (int path = 0; path < kPaths; ++path) {
    if (uneven && std::max({dims[0], dims[1], dims[2]}) > 2) continue;
    HaloFixture f(dims, uneven);
    if (!take_path(f, path)) continue;
    // Every rank adds 1 over its whole extent; an owned cell then holds the
    // number of ranks whose extent covers it.
    floe::Array<double> a(f.ex, f.v.count()), b(f.ex, f.v.count());
    std::vector<double> ones(f.v.count(), 1.0), twos(f.v.count(), 2.0);
    a.from_host(ones);
    b.from_host(twos);
    f.halo.scatter_add({a, b});
    std::vector<double> h = a.to_host(), h2 = b.to_host();
    // A rank's extent: kGhost layers below its box, kGhost + 1 above.
    std::vector<int> cover = ranks_reaching(f, floe::kGhost, floe::kGhost + 1);
    long bad = 0;
    for (int k = f.v.lo[2]; k < f.v.hi[2]; ++k)
      for (int j = f.v.lo[1]; j < f.v.hi[1]; ++j)
        for (int i = f.v.lo[0]; i < f.v.hi[0]; ++i) {
          floe::Index l = f.v.idx(i, j, k);
          if (h[l] != cover[l] || h2[l] != 2 * cover[l]) ++bad;
        }
    EXPECT_EQ(bad, 0) << grid_name(dims) << (uneven ? " uneven" : "") << path_name(path);
  }
}

TEST(Halo, NearScatterAddsTheLayerBesideTheBoxAsTheDeepOneDoesWholeOrAsFloats) {
  FLOE_REQUIRE_BACKEND();
  // Every rank adds 1 on its box and the one layer around it (what a splat of
  // particles in owned cells writes), 0 deeper: an owned cell then holds the
  // number of ranks whose box or layer covers it, by either round. Sent as
  // floats, x (no float: x - float(x) is 1e-9) arrives from each other rank rounded.
  const double x = 1 + 1e-9, other = double(float(x));
  for (const floe::Int3& dims : rank_grids())
  for (bool uneven : {false, true})
  for (int path = 0; path < kPaths; ++path) {
    if (uneven && std::max({dims[0], dims[1], dims[2]}) > 2) continue;
    HaloFixture f(dims, uneven);
    if (!take_path(f, path)) continue;
    std::vector<double> ring(f.v.count(), 0.0), ring_x(f.v.count(), 0.0);
    for (floe::Index l = 0; l < f.v.count(); ++l) {
      int c[3];
      f.v.ijk(l, c[0], c[1], c[2]);
      bool in = true;
      for (int a = 0; a < 3; ++a) in = in && c[a] >= f.v.lo[a] - 1 && c[a] <= f.v.hi[a];
      ring[l] = in ? 1.0 : 0.0;
      ring_x[l] = in ? x : 0.0;
    }
    floe::Array<double> near(f.ex, 0), deep(f.ex, 0), near_x(f.ex, 0), deep_x(f.ex, 0);
    near.from_host(ring);
    deep.from_host(ring);
    near_x.from_host(ring_x);
    deep_x.from_host(ring_x);
    f.halo.scatter_add_near({near, floe::HaloField::single(near_x)});
    f.halo.scatter_add({deep, floe::HaloField::single(deep_x)});
    std::vector<double> hn = near.to_host(), hd = deep.to_host();
    std::vector<double> hnx = near_x.to_host(), hdx = deep_x.to_host();
    std::vector<int> cover = ranks_reaching(f, 1, 1);
    long bad = 0, differ = 0, rounded = 0;
    for (int k = f.v.lo[2]; k < f.v.hi[2]; ++k)
      for (int j = f.v.lo[1]; j < f.v.hi[1]; ++j)
        for (int i = f.v.lo[0]; i < f.v.hi[0]; ++i) {
          floe::Index l = f.v.idx(i, j, k);
          bad += hn[l] != cover[l];
          differ += hn[l] != hd[l];
          double want = x + (cover[l] - 1) * other, tol = 1e-15 * cover[l];  // the adds' order
          rounded += std::abs(hnx[l] - want) > tol || std::abs(hdx[l] - want) > tol;
        }
    std::string what = grid_name(dims) + (uneven ? " uneven" : "") + path_name(path);
    EXPECT_EQ(bad, 0) << what;
    EXPECT_EQ(differ, 0) << what;
    EXPECT_EQ(rounded, 0) << what << ", as floats";
  }
}

TEST(Migration, KeepsEveryParticleAndPutsItWithItsOwner) {
  FLOE_REQUIRE_BACKEND();
  floe::Scene s = floe::test::scene_from(R"(
domain: {size: [1, 0.5, 0.5], cell_size: 0.0625}
materials: {water: {density: 1000}}
fluids: [{shape: box, material: water, min: [0, 0, 0], max: [1, 0.5, 0.5]}]
time: {frames: 1, fps: 30}
)");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::HostParticles hp = floe::to_host(sim.particles);
  long long n0 = hp.size(), ids0 = 0;
  for (auto id : hp.id) ids0 += id;
  // Kick every particle up to 1.5 cells in each direction, inside the domain.
  std::mt19937 rng(11 + sim.dec.rank);
  std::uniform_real_distribution<float> d(-1.5f * float(s.h), 1.5f * float(s.h));
  for (auto& x : hp.x) {
    x.x = std::clamp(x.x + d(rng), 0.001f, 0.999f);
    x.y = std::clamp(x.y + d(rng), 0.001f, 0.499f);
    x.z = std::clamp(x.z + d(rng), 0.001f, 0.499f);
  }
  sim.particles.x.from_host(hp.x);
  floe::migrate_particles(sim.exec, sim.dec, sim.grid.view, sim.particles);
  hp = floe::to_host(sim.particles);
  long long n1 = hp.size(), ids1 = 0, outside = 0;
  for (size_t p = 0; p < hp.x.size(); ++p) {
    ids1 += hp.id[p];
    int c[3] = {int(hp.x[p].x / s.h), int(hp.x[p].y / s.h), int(hp.x[p].z / s.h)};
    if (!sim.grid.view.owned(c[0], c[1], c[2])) ++outside;
  }
  long long local[3] = {n0 - n1, ids0 - ids1, outside}, global[3];
  MPI_Allreduce(local, global, 3, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  long long total = 0;
  MPI_Allreduce(&n1, &total, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_EQ(global[0], 0) << "particles lost or made";
  EXPECT_EQ(global[1], 0) << "identities changed";
  EXPECT_EQ(global[2], 0) << "particles left with a rank that does not own them";
  EXPECT_EQ(total, 16 * 8 * 8 * 8);
}

TEST(RankGrid, ThinAxesAreNotCutAndImpossibleSplitsSayWhatFits) {
  // One cell thick in z: any rank count cuts x and y only.
  EXPECT_EQ(floe::rank_grid({16, 8, 1}, 2, {0, 0, 0}, floe::kGhost + 1), (floe::Int3{2, 1, 1}));
  EXPECT_EQ(floe::rank_grid({16, 8, 1}, 8, {0, 0, 0}, floe::kGhost + 1), (floe::Int3{4, 2, 1}));
  // The least cut: a cube splits in 2 x 2 x 2 on 8 ranks, a long box along its length.
  EXPECT_EQ(floe::rank_grid({64, 64, 64}, 8, {0, 0, 0}, 4), (floe::Int3{2, 2, 2}));
  EXPECT_EQ(floe::rank_grid({64, 16, 16}, 2, {0, 0, 0}, 4), (floe::Int3{2, 1, 1}));
  try {
    floe::rank_grid({16, 8, 1}, 32, {0, 0, 0}, 4);
    ADD_FAILURE() << "32 ranks on 16 x 8 x 1 cells";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("8 ranks fit (at most 8)"), std::string::npos) << e.what();
  }
  // 7 ranks fit no grid of 16 x 8 x 4 cells, though 8 do: both neighbours named.
  try {
    floe::rank_grid({16, 8, 4}, 7, {0, 0, 0}, 4);
    ADD_FAILURE() << "7 ranks on 16 x 8 x 4 cells";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("6 or 8 ranks fit (at most 8)"), std::string::npos)
        << e.what();
  }
  try {
    floe::rank_grid({16, 8, 1}, 2, {1, 1, 2}, 4);
    ADD_FAILURE() << "z split on a one-cell axis";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("axis z"), std::string::npos) << e.what();
  }
}
