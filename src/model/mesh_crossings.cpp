// Where a mesh's part thinner than a cell lies across the line between two
// cell centres: the distance sampled at centres and corners cannot see it (a
// plate between a row of centres and a row of corners is outside at both), the
// line's crossings with the surface can (it enters and leaves between them).
#include <algorithm>
#include <cmath>

#include "model/mesh.hpp"

namespace floe {

namespace {

/// Twice the signed area of (a, b, (pu, pv)) in the plane of axes u and v.
double edge(const std::array<double, 3>& a, const std::array<double, 3>& b, double pu, double pv,
            int u, int v) {
  return (b[u] - a[u]) * (pv - a[v]) - (b[v] - a[v]) * (pu - a[u]);
}

/// Where a line along an axis meets the surface: the line (its index among
/// the lattice's lines) and the coordinate along it.
struct Hit {
  std::size_t line;
  double s;
  bool operator<(const Hit& o) const { return line != o.line ? line < o.line : s < o.s; }
};

}  // namespace

std::array<std::vector<unsigned char>, 3> crossed_twice(const TriangleMesh& m, double h,
                                                        const std::array<int, 3>& first,
                                                        const std::array<int, 3>& n) {
  // The lines' coordinates from the global cell index alone, so that every
  // rank whose extent holds a line finds the same point on it (a line along a
  // mesh's edge is then in or out of its triangles on every rank alike).
  auto centre = [&](int w, int i) { return (first[w] + i + 0.5) * h; };
  const std::size_t count = std::size_t(n[0]) * n[1] * n[2];
  const std::size_t stride[3] = {1, std::size_t(n[0]), std::size_t(n[0]) * n[1]};
  std::array<std::vector<unsigned char>, 3> out;
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    std::vector<Hit> hits;
    for (const std::array<int, 3>& t : m.triangles) {
      const std::array<double, 3>& A = m.vertices[t[0]];
      const std::array<double, 3>& B = m.vertices[t[1]];
      const std::array<double, 3>& C = m.vertices[t[2]];
      const double area = edge(A, B, C[u], C[v], u, v);
      if (area == 0) continue;  // along the lines: its neighbours hold what crosses it
      // The lines (through the centres' u, v) within the triangle's shadow,
      // and one more either side: the test below decides.
      auto lowest = [&](int w, double lo) {
        return std::max(0, int(std::floor(lo / h - 0.5)) - first[w]);
      };
      auto highest = [&](int w, double hi) {
        return std::min(n[w] - 1, int(std::ceil(hi / h - 0.5)) - first[w]);
      };
      const int j0 = lowest(u, std::min({A[u], B[u], C[u]}));
      const int j1 = highest(u, std::max({A[u], B[u], C[u]}));
      const int k0 = lowest(v, std::min({A[v], B[v], C[v]}));
      const int k1 = highest(v, std::max({A[v], B[v], C[v]}));
      for (int k = k0; k <= k1; ++k)
        for (int j = j0; j <= j1; ++j) {
          const double pu = centre(u, j), pv = centre(v, k);
          double wa = edge(B, C, pu, pv, u, v), wb = edge(C, A, pu, pv, u, v);
          double wc = edge(A, B, pu, pv, u, v);
          if (area < 0) wa = -wa, wb = -wb, wc = -wc;
          // Edges and vertices included: a line through one meets each triangle
          // there at the same point, counted once below, whatever the winding.
          if (wa < 0 || wb < 0 || wc < 0) continue;
          const double s = (wa * A[a] + wb * B[a] + wc * C[a]) / std::abs(area);
          hits.push_back({std::size_t(k) * n[u] + j, s});
        }
    }
    std::sort(hits.begin(), hits.end());
    std::vector<unsigned char>& marks = out[a];
    marks.assign(count, 0);
    const double same = 1e-9 * h;  // one point of the surface, met by several triangles
    for (std::size_t q = 0; q < hits.size(); ++q) {
      const Hit& x = hits[q];
      if (q > 0 && hits[q - 1].line == x.line && x.s - hits[q - 1].s <= same) continue;
      const int below = int(std::floor(x.s / h - 0.5)) - first[a];  // the centre below it
      if (below < 0 || below + 1 >= n[a]) continue;
      int c[3];
      c[a] = below + 1, c[u] = int(x.line % n[u]), c[v] = int(x.line / n[u]);
      unsigned char& mark = marks[c[0] * stride[0] + c[1] * stride[1] + c[2] * stride[2]];
      mark = mark < 2 ? mark + 1 : mark;
    }
    for (unsigned char& mark : marks) mark = mark >= 2;
  }
  return out;
}

}  // namespace floe
