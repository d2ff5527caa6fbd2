// What the two projections share (project_pressure.cpp, project_density.cpp):
// the system's assembly on the grid and the two-phase faces.
#pragma once
#include <array>

#include "backend/array.hpp"
#include "backend/exec.hpp"
#include "model/grid.hpp"

namespace floe {

struct Scene;
struct Simulation;

/// rhs = target - h div u and the diagonal of every unknown cell (both stored
/// on the grid), from face velocities u (through the open share of faces a
/// mesh cuts, cut_divergence) and coefficients coef; the target is 0
/// (Sec. 3.1), or without u the density projection's (`share_h`: its share
/// times h, density_target). Free surface: the
/// liquid cells are the unknowns, ghost fluid at the surface. Closed
/// (two-phase): every open cell is, its diagonal the sum of its faces'
/// coefficients (0 at walls).
void assemble_cells(const Exec& ex, MacGrid& g, const std::array<Array<double>, 3>* u,
                    const std::array<Array<double>, 3>& coef, double share_h, bool closed);

/// The solve's face coefficients: coef itself, or with mesh obstacles coef
/// times each face's open share into g.open_coef (Batty et al. 2007: the
/// operator weighs a face by the area liquid can cross; the faces' update,
/// u -= coef grad P, does not).
const std::array<Array<double>, 3>& cut_coef(const Exec& ex, MacGrid& g,
                                             const std::array<Array<double>, 3>& coef);

/// Two-phase faces: the combined coefficient into g.mix, and the velocity the
/// solve sees, that of the phase the face lies in (liquid where the liquid
/// share of its span is at least 1/2), into um.
void two_phase_faces(const Exec& ex, MacGrid& g, double air_coef,
                     std::array<Array<double>, 3>& um);

/// Whether a liquid region may be sealed in by walls and obstacles with air
/// elsewhere (sealed_regions.cpp): only with obstacles.
bool may_seal(const Scene& scene);

/// Takes each sealed liquid region's mean out of the density solve's
/// right-hand side (g.rhs, from assemble_cells; the free-surface system): a
/// region with no air beside it and no open face is singular in that system,
/// and solvable only so. Uses g.potential as scratch.
void balance_sealed_regions(Simulation& sim);

}  // namespace floe
