// Moving mesh obstacles (an obstacle's `motion`): each step they go where
// their motion puts them at the step's end; their cells, their distance, the
// faces' open shares and the fill are made again there, and each face between
// one of them and an open cell, or that one cuts, takes its velocity there,
// (pose_end(pose_start^-1(x)) - x) / dt, so the projection holds
// u . n = u_solid . n on it (on a cut face for the share the obstacle covers).
#include <vector>

#include "backend/for_each.hpp"
#include "kernels/faces_k.hpp"
#include "kernels/obstacles_k.hpp"
#include "stages/stages.hpp"
#include "state/make_grid.hpp"

namespace floe {

ObstacleMotion obstacle_motion(const Simulation& sim, double dt) {
  const Scene& s = sim.scene;
  ObstacleMotion m{Array<Pose>(sim.exec, 0), ColliderMotion{}};
  if (!s.obstacles_move()) return m;
  // Each obstacle's pose at the step's start and end (a still one's twice the same).
  int n = int(s.colliders.size());
  std::vector<Pose> table(2 * n);
  for (int i = 0; i < n; ++i) {
    table[2 * i] = s.colliders[i].motion.at(sim.time);
    table[2 * i + 1] = s.colliders[i].motion.at(sim.time + dt);
  }
  m.poses.from_host(table);
  m.at = ColliderMotion{sim.grid.mover.data(), m.poses.data(), 1.0 / dt, sim.grid.view};
  return m;
}

void move_obstacles(Simulation& sim, double dt) {
  const Scene& s = sim.scene;
  MacGrid& g = sim.grid;
  place_obstacles(sim.exec, s, g, sim.time + dt);
  ObstacleMotion motion = obstacle_motion(sim, dt);
  const Pose* T = motion.poses.data();
  GridView v = g.view;
  const int* solid = g.solid.data();
  const int* mover = g.mover.data();
  const double* phi = g.collider.data();
  double inv_dt = 1.0 / dt;
  for (int a = 0; a < 3; ++a) {
    double* wall = g.wall_u[a].data();
    const double* open = g.open[a].data();
    FLOE_FOR(sim.exec, v.count(), l, {
      wall[l] = 0;
      if (!has_low_cell(v, a, l)) return;
      Index c;
      if (boundary_face(v, solid, a, l)) {
        c = solid[l] ? l : l - v.stride(a);  // the solid side
        // A wall or a box obstacle, even beside a mesh (its nearest): no velocity.
        if (phi[c] >= 0) return;
      } else if (open[l] < 1) {
        Index m = l - v.stride(a);  // a face a mesh cuts: the nearer side's mesh
        c = phi[m] < phi[l] ? m : l;
      } else {
        return;
      }
      int k = mover[c];
      if (k < 0) return;
      int i, j, m;
      v.ijk(l, i, j, m);
      double x[3] = {(i + 0.5) * v.h, (j + 0.5) * v.h, (m + 0.5) * v.h}, x0[3], x1[3];
      x[a] -= 0.5 * v.h;  // the face's centre
      T[2 * k].undo(x, x0);
      T[2 * k + 1].apply(x0, x1);
      wall[l] = (x1[a] - x[a]) * inv_dt;
    });
  }
}

}  // namespace floe
