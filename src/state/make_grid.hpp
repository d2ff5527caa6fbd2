// The grid of this rank's box as the scene and the decomposition make it, and
// the scene's walls and obstacles in the form kernels take.
#pragma once

#include "decomposition/decomposition.hpp"
#include "kernels/obstacles_k.hpp"
#include "model/grid.hpp"
#include "model/scene.hpp"

namespace floe {

/// \brief The index space of this rank's box of cells of size h.
GridView view_of(const Decomposition& dec, double h);

/// \brief The scene's static boxes in the form kernels take.
ObstacleList obstacle_list(const Scene& scene);
/// \brief Walls and obstacles in the form kernels take (particles kept 1e-4 h inside).
DomainBox domain_box(const Scene& scene);
/// \brief domain_box with the static meshes too (their distance on the grid g).
DomainBox domain_box(const Scene& scene, const MacGrid& g);

/// \brief Builds the grid of this rank's box; marks walls and obstacles solid
/// (the moving ones where they are at `time`).
MacGrid make_grid(const Exec& ex, const Scene& scene, const Decomposition& dec, double time = 0);

/// \brief Marks the cells solid that walls and obstacles fill at `time` (a
/// mesh's: those it leaves no face of open), the mesh obstacles' distance and
/// faces' open shares with them, and what a full cell's particles put in each
/// cell (`fill`): make_grid's, again each step where obstacles move.
void place_obstacles(const Exec& ex, const Scene& scene, MacGrid& g, double time);

}  // namespace floe
