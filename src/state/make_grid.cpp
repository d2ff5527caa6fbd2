#include "state/make_grid.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "backend/for_each.hpp"
#include "kernels/faces_k.hpp"
#include "model/mesh.hpp"

namespace floe {

ObstacleList obstacle_list(const Scene& scene) {
  if (int(scene.obstacles.size()) > kMaxObstacles)
    throw std::runtime_error("at most " + std::to_string(kMaxObstacles) + " static obstacles");
  ObstacleList obs{};
  obs.n = int(scene.obstacles.size());
  for (int o = 0; o < obs.n; ++o)
    for (int a = 0; a < 3; ++a) {
      obs.lo[o][a] = scene.obstacles[o].lo[a];
      obs.hi[o][a] = scene.obstacles[o].hi[a];
    }
  return obs;
}

DomainBox domain_box(const Scene& scene) {
  DomainBox box;
  for (int a = 0; a < 3; ++a) box.hi[a] = scene.cells[a] * scene.h;
  box.eps = 1e-4 * scene.h;
  // Two cells past an open face: more than a step's move (CFL 1), inside the
  // ghost layers the transfers' stencils reach.
  for (int f = 0; f < 6; ++f) box.past[f] = scene.open[f] ? 2 * scene.h : -box.eps;
  box.obs = obstacle_list(scene);
  return box;
}

DomainBox domain_box(const Scene& scene, const MacGrid& g) {
  DomainBox box = domain_box(scene);
  if (g.collider.size() > 0) box.col = ColliderField{g.collider.data(), g.view};
  return box;
}

GridView view_of(const Decomposition& dec, double h) {
  GridView v;
  for (int a = 0; a < 3; ++a) {
    v.lo[a] = dec.lo[a];
    v.hi[a] = dec.hi[a];
    v.n[a] = dec.cells[a];
    v.ex[a] = dec.hi[a] - dec.lo[a] + 2 * kGhost + 1;
  }
  v.h = h;
  if (v.count() >= (Index(1) << 32))
    throw std::runtime_error("a rank's box of " + std::to_string(v.count()) +
                             " cells (ghost layers included) is over 2^32: use more ranks");
  return v;
}

namespace {
/// Exact within 4 cells of a mesh's surface: what pushes particles out reads no further.
constexpr int kBand = 4;

/// The mesh obstacles' distances, once per grid: the still ones' at the cell
/// centres of the extent (the least of them, and which) and at the cells'
/// corners, and each moving one's in its rest frame on a lattice of spacing h
/// around it. Without moving ones the still distances are the fields themselves.
void build_collider_fields(const Exec& ex, const Scene& scene, MacGrid& g) {
  const GridView& v = g.view;
  std::array<double, 3> origin, node_origin;
  std::array<int, 3> n, nodes;
  for (int a = 0; a < 3; ++a) {
    origin[a] = (v.lo[a] - kGhost + 0.5) * v.h, n[a] = v.ex[a];
    node_origin[a] = (v.lo[a] - kGhost) * v.h, nodes[a] = v.ex[a] + 1;
  }
  std::vector<double> phi(v.count(), 1e300), corner(Index(nodes[0]) * nodes[1] * nodes[2], 1e300);
  std::vector<double> rest;
  std::vector<int> which(v.count(), -1);
  std::array<std::vector<char>, 3> thin;  // the still meshes' thin parts across faces
  const std::array<int, 3> first = {v.lo[0] - kGhost, v.lo[1] - kGhost, v.lo[2] - kGhost};
  for (std::size_t i = 0; i < scene.colliders.size(); ++i) {
    const Collider& c = scene.colliders[i];
    if (c.moves()) {
      RestField f{Index(rest.size()), {0, 0, 0}, {0, 0, 0}, int(i)};
      std::array<double, 3> o;
      std::array<int, 3> m;
      for (int a = 0; a < 3; ++a) {
        o[a] = f.origin[a] = c.shape.mesh->lo[a] - (kBand + 1) * v.h;
        m[a] = f.n[a] = int(std::ceil((c.shape.mesh->hi[a] - o[a]) / v.h)) + kBand + 2;
      }
      std::vector<double> d = signed_distance(*c.shape.mesh, v.h, o, m, kBand);
      rest.insert(rest.end(), d.begin(), d.end());
      g.rest_field.push_back(f);
      continue;
    }
    std::vector<double> d = signed_distance(*c.shape.mesh, v.h, origin, n, kBand);
    for (std::size_t l = 0; l < d.size(); ++l)
      if (d[l] < phi[l]) phi[l] = d[l], which[l] = int(i);
    d = signed_distance(*c.shape.mesh, v.h, node_origin, nodes, kBand);
    for (std::size_t l = 0; l < d.size(); ++l) corner[l] = std::min(corner[l], d[l]);
    std::array<std::vector<unsigned char>, 3> twice = crossed_twice(*c.shape.mesh, v.h, first, n);
    for (int a = 0; a < 3; ++a)
      for (std::size_t l = 0; l < twice[a].size(); ++l)
        if (twice[a][l]) {
          if (thin[a].empty()) thin[a].assign(v.count(), 0);
          thin[a][l] = 1;
        }
  }
  for (int a = 0; a < 3; ++a) {  // kept only on an axis where a face is shut
    g.thin[a] = Array<char>(ex, 0);
    if (!thin[a].empty()) g.thin[a].from_host(thin[a]);
  }
  g.collider = Array<double>(ex, 0);
  g.collider.from_host(phi);
  g.corner = Array<double>(ex, 0);
  g.corner.from_host(corner);
  if (!scene.obstacles_move()) return;
  g.mover = Array<int>(ex, 0);
  g.mover.from_host(which);
  g.still_phi = Array<double>(ex, 0);
  g.still_phi.from_host(phi);
  g.still_corner = Array<double>(ex, 0);
  g.still_corner.from_host(corner);
  g.still_mover = Array<int>(ex, 0);
  g.still_mover.from_host(which);
  g.rest_phi = Array<double>(ex, 0);
  g.rest_phi.from_host(rest);
}

/// Each moving mesh's distance where its pose at `time` puts it, into phi
/// where less (and which mesh into mover, if given): its rest-frame distance
/// (trilinear; past its lattice, far outside) at the point the pose takes to
/// each point of a lattice of `nodes` points from local (0, 0, 0) of the
/// extent, `shift` cells up each axis (1/2: the cell centres; 0: the corners).
void add_moving_distance(const Exec& ex, const Scene& scene, MacGrid& g, double time,
                         const int nodes[3], double shift, double* phi, int* mover) {
  GridView v = g.view;
  const double* rest = g.rest_phi.data();
  const Index count = Index(nodes[0]) * nodes[1] * nodes[2];
  const int n0 = nodes[0], n1 = nodes[1];
  for (const RestField& f : g.rest_field) {
    const Pose pose = scene.colliders[f.collider].motion.at(time);
    const RestField rf = f;
    double far = kBand * v.h;
    FLOE_FOR(ex, count, l, {
      int c[3] = {int(l % n0), int((l / n0) % n1), int(l / (Index(n0) * n1))};
      double x[3], q[3];
      for (int a = 0; a < 3; ++a) x[a] = (c[a] + v.lo[a] - kGhost + shift) * v.h;
      pose.undo(x, q);
      int b[3];
      double t[3];
      for (int a = 0; a < 3; ++a) {
        double s = (q[a] - rf.origin[a]) / v.h;
        b[a] = int(floor(s));
        t[a] = s - b[a];
        if (b[a] < 0 || b[a] + 1 >= rf.n[a]) return;  // past its lattice: far outside it
      }
      const Index s[3] = {1, Index(rf.n[0]), Index(rf.n[0]) * rf.n[1]};
      Index base = rf.offset + (Index(b[2]) * rf.n[1] + b[1]) * rf.n[0] + b[0];
      double d = trilinear(rest, base, s, t);
      if (d < far && d < phi[l]) {
        phi[l] = d;
        if (mover) mover[l] = rf.collider;
      }
    });
  }
}

/// The mesh obstacles where they are at `time`: the still ones' distance,
/// then each moving one's, the least of all in `collider` (with which it is
/// in `mover`) and at the corners in `corner`.
void mark_colliders(const Exec& ex, const Scene& scene, MacGrid& g, double time) {
  if (!scene.obstacles_move()) return;
  const GridView& v = g.view;
  g.collider.assign(g.still_phi);
  g.mover.assign(g.still_mover);
  g.corner.assign(g.still_corner);
  const int cells[3] = {v.ex[0], v.ex[1], v.ex[2]};
  const int nodes[3] = {v.ex[0] + 1, v.ex[1] + 1, v.ex[2] + 1};
  add_moving_distance(ex, scene, g, time, cells, 0.5, g.collider.data(), g.mover.data());
  add_moving_distance(ex, scene, g, time, nodes, 0.0, g.corner.data(), nullptr);
}

/// The open share of the low (side 0) or high (side 1) face on axis a of the
/// cell at l, local (c): open_share from its corners (cell_face_share), but 0
/// where its corners see it wholly open and a still mesh's part thinner than a
/// cell lies across it (crossed_twice; the extent's last high faces carry no mark).
FLOE_HD inline double mesh_face_share(const GridView& v, const double* corner,
                                      const char* thin_x, const char* thin_y,
                                      const char* thin_z, int a, int side, const int c[3],
                                      Index l) {
  const double share = cell_face_share(v, corner, a, side, c);
  const char* thin = a == 0 ? thin_x : a == 1 ? thin_y : thin_z;
  if (!thin || share != 1.0 || (side && c[a] + 1 >= v.ex[a])) return share;
  return thin[side ? l + v.stride(a) : l] ? 0.0 : share;
}

/// Each face's open share where a mesh cuts it (open_share from its corners;
/// 1 elsewhere, and on the faces of a solid cell, whose velocity is the
/// wall's); first the cells no face of which a mesh leaves open are made
/// solid, as a box obstacle's are. A cell whose centre a mesh holds but
/// whose corner it does not stays open, its faces weighed by what is open of
/// them: no staircase where a mesh cuts a cell past its centre.
void compute_open_faces(const Exec& ex, MacGrid& g) {
  GridView v = g.view;
  int* solid = g.solid.data();
  const double* phi = g.collider.data();
  const double* corner = g.corner.data();
  const int e0 = v.ex[0], e1 = v.ex[1];
  // A still mesh's part thinner than a cell across a face that its corners see
  // wholly open (crossed_twice): shut.
  const char* thin_x = g.thin[0].size() > 0 ? g.thin[0].data() : nullptr;
  const char* thin_y = g.thin[1].size() > 0 ? g.thin[1].data() : nullptr;
  const char* thin_z = g.thin[2].size() > 0 ? g.thin[2].data() : nullptr;
  // A cell's corners lie within sqrt(3) h / 2 of its centre, and the distance
  // changes by at most sqrt(3) times the way there (each axis's slope at most
  // 1, a moving mesh's trilinear read too): a centre 1.5 h out (or in) has
  // every corner out (in), and says so without them (the same shares: a
  // whole square's is 1 exactly).
  const double reach = 1.5 * v.h;
  // A face onto a wall or a box (solid 1, from mark_solid) opens nothing: a
  // cell open only that way would have no unknown beside it. The mesh's own
  // solid cells are marked 2 as they are found, so the test reads only the
  // marks no thread writes.
  // A cell whose centre the mesh holds with both faces on one axis more than
  // half open holds a part thinner than the cell (a plane through a cell past
  // its centre leaves each face less than half): solid, so such a wall still
  // holds the liquid back (open, the liquid went through it).
  FLOE_FOR(ex, v.count(), l, {
    if (solid[l] || phi[l] >= reach) return;
    bool open = false, thin = false;
    if (phi[l] > -reach) {
      int c[3] = {int(l % e0), int((l / e0) % e1), int(l / (Index(e0) * e1))};
      for (int a = 0; a < 3; ++a) {
        double share[2];
        for (int side = 0; side < 2; ++side) {
          bool inside = side ? c[a] + 1 < v.ex[a] : c[a] > 0;
          Index m = side ? l + v.stride(a) : l - v.stride(a);
          share[side] = mesh_face_share(v, corner, thin_x, thin_y, thin_z, a, side, c, l);
          // (past the extent's last layer: by the share alone, as every rank reads it)
          open = open || ((!inside || solid[m] != 1) && share[side] > 0);
        }
        thin = thin || (phi[l] < 0 && share[0] > 0.5 && share[1] > 0.5);
      }
    }
    if (!open || thin) solid[l] = 2;
  });
  for (int a = 0; a < 3; ++a) {
    double* share = g.open[a].data();
    FLOE_FOR(ex, v.count(), l, {
      share[l] = 1.0;
      if (!has_low_cell(v, a, l) || solid[l] || solid[l - v.stride(a)]) return;
      if (phi[l] >= reach && phi[l - v.stride(a)] >= reach) return;
      int c[3] = {int(l % e0), int((l / e0) % e1), int(l / (Index(e0) * e1))};
      share[l] = mesh_face_share(v, corner, thin_x, thin_y, thin_z, a, 0, c, l);
    });
  }
}

/// A cell is solid outside the domain (but past an open face, and only there:
/// not past two faces at an edge), or when its centre lies in a box obstacle.
void mark_solid(const Exec& ex, const Scene& scene, MacGrid& g) {
  GridView v = g.view;
  ObstacleList obs = obstacle_list(scene);
  int* solid = g.solid.data();
  int open[6];
  for (int f = 0; f < 6; ++f) open[f] = scene.open[f] ? 1 : 0;
  FLOE_FOR(ex, v.count(), l, {
    int c[3];
    v.ijk(l, c[0], c[1], c[2]);
    int s = 0, past_open = 0;
    for (int a = 0; a < 3; ++a) {
      bool low = c[a] < 0, high = c[a] >= v.n[a];
      if (low || high) {
        if (open[2 * a + (high ? 1 : 0)])
          ++past_open;
        else
          s = 1;
      }
    }
    if (past_open > 1) s = 1;
    double centre[3] = {(c[0] + 0.5) * v.h, (c[1] + 0.5) * v.h, (c[2] + 0.5) * v.h};
    for (int o = 0; o < obs.n; ++o)
      if (obs.inside(o, centre)) s = 1;
    solid[l] = s;
  });
}

/// `fill`: what a full cell's particles put in each cell, walls and meshes counted.
void compute_fill(const Exec& ex, MacGrid& g) {
  GridView v = g.view;
  const int* solid = g.solid.data();
  double* fill = g.fill.data();
  // Particles filling the open space evenly put, through the trilinear kernel,
  // 0.75 of a cell's weight in the cell and 0.125 in each face neighbour per
  // axis; next to a wall part of that lands in the solid. `fill` is what
  // remains, so the liquid fraction of a full cell is 1 beside walls too. A
  // cell a mesh cuts counts the share of it open, 1/2 + phi / h (a plane
  // through the cell at distance phi from its centre), so liquid against a
  // slope reads full, not as air. A cell whose centre a mesh holds counts as
  // none: the seeds and the kernel's reach leave its sliver empty (its own
  // fraction is its neighbour's, extend_fraction_into_meshes).
  const double* phi = g.collider.size() > 0 ? g.collider.data() : nullptr;
  FLOE_FOR(ex, v.count(), l, {
    int c[3];
    v.ijk(l, c[0], c[1], c[2]);
    if (!v.interior(c[0], c[1], c[2])) {
      fill[l] = 1.0;
      return;
    }
    double f = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          double k = (dx ? 0.125 : 0.75) * (dy ? 0.125 : 0.75) * (dz ? 0.125 : 0.75);
          Index m = l + dx * v.stride(0) + dy * v.stride(1) + dz * v.stride(2);
          double open = solid[m] ? 0.0 : 1.0;
          if (phi && !solid[m]) open = phi[m] < 0 ? 0.0 : cell_open_share(phi[m], v.h);
          f += k * open;
        }
    fill[l] = f > 0 ? f : 1.0;
  });
}

}  // namespace

void place_obstacles(const Exec& ex, const Scene& scene, MacGrid& g, double time) {
  mark_solid(ex, scene, g);
  if (!scene.colliders.empty()) {
    mark_colliders(ex, scene, g, time);
    compute_open_faces(ex, g);
  }
  compute_fill(ex, g);
}

MacGrid make_grid(const Exec& ex, const Scene& scene, const Decomposition& dec, double time) {
  MacGrid g;
  g.view = view_of(dec, scene.h);
  GridView& v = g.view;
  Index n = v.count();
  for (int a = 0; a < 3; ++a) {
    g.u[a] = Array<double>(ex, n);
    g.u_old[a] = Array<double>(ex, n);
    g.weight[a] = Array<double>(ex, n);
    g.coef[a] = Array<double>(ex, n);
    g.valid[a] = Array<int>(ex, n);
    g.u[a].zero();
    if (scene.air >= 0) {
      g.ua[a] = Array<double>(ex, n);
      g.ua_old[a] = Array<double>(ex, n);
      g.mix[a] = Array<double>(ex, n);
      g.seen[a] = Array<double>(ex, n);
      g.valid_a[a] = Array<int>(ex, n);
      g.ua[a].zero();
    }
  }
  g.fraction = Array<double>(ex, n);
  g.pressure = Array<double>(ex, n);
  g.rhs = Array<double>(ex, n);
  g.cell = Array<int>(ex, n);
  g.solid = Array<int>(ex, n);
  if (!scene.bodies.empty()) g.body = Array<int>(ex, n);  // project_pressure's body cells
  if (scene.flip.density_projection > 0) g.potential = Array<double>(ex, n);
  g.pressure.zero();

  if (scene.obstacles_move())
    for (int a = 0; a < 3; ++a) {
      g.wall_u[a] = Array<double>(ex, n);
      g.wall_u[a].zero();
    }
  g.fill = Array<double>(ex, n);
  if (!scene.colliders.empty()) {
    for (int a = 0; a < 3; ++a) g.open[a] = Array<double>(ex, n), g.open_coef[a] = Array<double>(ex, n);
    build_collider_fields(ex, scene, g);
  }
  place_obstacles(ex, scene, g, time);
  return g;
}


}  // namespace floe
