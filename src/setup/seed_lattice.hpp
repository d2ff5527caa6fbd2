// Where seeding puts particles: k^3 per cell (k = cbrt(particles_per_cell)), one per
// sub-cell, jittered by a hash of the global cell and sub-cell index and the seed,
// so any rank count seeds the same global set. The scene check asks it whether a
// shape would hold any particle at all.
#pragma once
#include <array>

#include "model/scene.hpp"

namespace floe {

/// \brief The shape's bounding box (what it can seed lies inside).
void shape_bounds(const Shape& shape, Vec3& lo, Vec3& hi);

/// \brief k, the particles along each axis of a cell.
int seeds_per_axis(const Scene& s);

/// \brief Where seeding puts particle q (of k^3) of cell c.
void seed_position(const Scene& s, const std::array<int, 3>& c, int q, int k, double p[3]);

/// \brief Whether seeding would put any particle inside `shape` (the lattice of
/// seed_position; obstacles and other shapes not counted).
bool seeds_anything(const Shape& shape, const Scene& s);

}  // namespace floe
