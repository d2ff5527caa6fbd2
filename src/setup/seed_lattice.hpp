// Where seeding puts particles: k^3 per cell (k = cbrt(particles_per_cell)), one per
// sub-cell, jittered by a hash of the global cell and sub-cell index and the seed,
// so any rank count seeds the same global set. The scene check asks it whether a
// shape would hold any particle at all, and which cells a source or sink covers.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "model/scene.hpp"

namespace floe {

/// \brief The shape's bounding box (what it can seed lies inside).
void shape_bounds(const Shape& shape, Vec3& lo, Vec3& hi);

/// \brief k, the particles along each axis of a cell.
int seeds_per_axis(const Scene& s);

/// \brief Where seeding puts particle q (of k^3) of cell c.
void seed_position(const Scene& s, const std::array<int, 3>& c, int q, int k, double p[3]);

/// \brief The global cells (k n_y + j) n_x + i whose centre lies in `shape`,
/// inside the domain and out of every obstacle, ascending, at most `most` of
/// them: where a source seeds and a sink drains.
std::vector<std::int64_t> covered_cells(const Shape& shape, const Scene& s,
                                        std::size_t most = std::size_t(-1));

/// \brief Whether seeding would put any particle inside `shape` (the lattice of
/// seed_position; obstacles and other shapes not counted).
bool seeds_anything(const Shape& shape, const Scene& s);

}  // namespace floe
