#include "setup/seed_lattice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "kernels/hash_k.hpp"

namespace floe {

void shape_bounds(const Shape& sh, Vec3& lo, Vec3& hi) {
  for (int a = 0; a < 3; ++a) {
    double r = sh.kind == ShapeKind::cylinder && a == sh.axis ? 0.5 * sh.height : sh.radius;
    bool boxed = sh.kind == ShapeKind::box || sh.kind == ShapeKind::mesh;  // lo, hi set
    lo[a] = boxed ? sh.lo[a] : sh.center[a] - r;
    hi[a] = boxed ? sh.hi[a] : sh.center[a] + r;
  }
}

int seeds_per_axis(const Scene& s) {
  return int(std::lround(std::cbrt(double(s.flip.particles_per_cell))));
}

/// Where seeding puts particle q (of k^3) of cell c: its sub-cell's centre, jittered
/// by a hash of its id and the seed.
void seed_position(const Scene& s, const std::array<int, 3>& c, int q, int k, double p[3]) {
  std::int64_t cell = (std::int64_t(c[2]) * s.cells[1] + c[1]) * s.cells[0] + c[0];
  std::int64_t id = cell * s.flip.particles_per_cell + q;
  int sq[3] = {q % k, (q / k) % k, q / (k * k)};
  double sub = s.h / k;
  for (int a = 0; a < 3; ++a) {
    double j = (unit_random(std::uint64_t(id) * 3 + a + (std::uint64_t(s.flip.seed) << 40)) - 0.5);
    p[a] = c[a] * s.h + (sq[a] + 0.5 + s.flip.jitter * j) * sub;
  }
}

std::vector<std::int64_t> covered_cells(const Shape& shape, const Scene& s, std::size_t most) {
  std::vector<std::int64_t> out;
  Vec3 lo, hi;
  shape_bounds(shape, lo, hi);
  int c0[3], c1[3];
  for (int a = 0; a < 3; ++a) {
    if (!(lo[a] <= hi[a])) return out;  // NaN
    // Floating point first: a shape may lie far past any int.
    c0[a] = int(std::max(0.0, std::floor(lo[a] / s.h - 0.5)));
    c1[a] = int(std::min(double(s.cells[a] - 1), std::ceil(hi[a] / s.h - 0.5)));
    if (c0[a] > c1[a]) return out;
  }
  for (int k = c0[2]; k <= c1[2]; ++k)
    for (int j = c0[1]; j <= c1[1]; ++j)
      for (int i = c0[0]; i <= c1[0]; ++i) {
        Vec3 p{(i + 0.5) * s.h, (j + 0.5) * s.h, (k + 0.5) * s.h};
        if (!shape.contains(p)) continue;
        bool blocked = false;
        for (const Shape& o : s.obstacles) blocked = blocked || o.contains(p);
        for (const Collider& o : s.colliders) blocked = blocked || o.shape.contains(p);
        if (blocked) continue;
        out.push_back((std::int64_t(k) * s.cells[1] + j) * s.cells[0] + i);
        if (out.size() >= most) return out;
      }
  return out;
}

bool seeds_anything(const Shape& shape, const Scene& s) {
  int k = seeds_per_axis(s);
  Vec3 lo, hi;
  shape_bounds(shape, lo, hi);
  // Cell indices clamped to the grid in floating point first: a shape may lie
  // far past any int.
  auto cell_of = [&](double x, int a) {
    double c = std::floor(x / s.h);
    return int(std::min(std::max(c, -1.0), double(s.cells[a])));
  };
  int c0[3], c1[3];
  for (int a = 0; a < 3; ++a) {
    if (!(lo[a] <= hi[a])) return false;  // NaN
    c0[a] = std::max(0, cell_of(lo[a], a));
    c1[a] = std::min(s.cells[a] - 1, cell_of(hi[a], a));
    if (c0[a] > c1[a]) return false;  // wholly outside the domain
  }
  // The cell at the shape's middle first: most shapes hold it, and the scan ends there.
  std::array<int, 3> mid;
  for (int a = 0; a < 3; ++a) {
    double m = shape.middle()[a];
    mid[a] = std::isfinite(m) ? std::min(std::max(cell_of(m, a), c0[a]), c1[a]) : c0[a];
  }
  auto holds = [&](const std::array<int, 3>& c) {
    for (int q = 0; q < k * k * k; ++q) {
      double p[3];
      seed_position(s, c, q, k, p);
      if (shape.contains({p[0], p[1], p[2]})) return true;
    }
    return false;
  };
  if (holds(mid)) return true;
  // A scan past 2^22 cells would cost more than the check is worth (a
  // mis-sized grid is refused later, before any rank allocates): assume it seeds.
  double cells = 1;
  for (int a = 0; a < 3; ++a) cells *= double(c1[a] - c0[a] + 1);
  if (cells > double(1 << 22)) return true;
  for (int ck = c0[2]; ck <= c1[2]; ++ck)
    for (int cj = c0[1]; cj <= c1[1]; ++cj)
      for (int ci = c0[0]; ci <= c1[0]; ++ci)
        if (holds({ci, cj, ck})) return true;
  return false;
}

}  // namespace floe
