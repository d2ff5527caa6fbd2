// What the two projections share (project_pressure.cpp, project_density.cpp):
// the system's assembly on the grid and the two-phase faces.
#pragma once
#include <array>

#include "backend/array.hpp"
#include "backend/exec.hpp"
#include "model/grid.hpp"

namespace floe {

/// rhs = target - h div u and the diagonal of every unknown cell (both stored
/// on the grid), from face velocities u and coefficients coef; the target is 0
/// (Sec. 3.1), or without u the density projection's (`share_h`: its share
/// times h, density_target). Free surface: the
/// liquid cells are the unknowns, ghost fluid at the surface. Closed
/// (two-phase): every open cell is, its diagonal the sum of its faces'
/// coefficients (0 at walls).
void assemble_cells(const Exec& ex, MacGrid& g, const std::array<Array<double>, 3>* u,
                    const std::array<Array<double>, 3>& coef, double share_h, bool closed);

/// Two-phase faces: the combined coefficient into g.mix, and the velocity the
/// solve sees, that of the phase the face lies in (liquid where the liquid
/// share of its span is at least 1/2), into um.
void two_phase_faces(const Exec& ex, MacGrid& g, double air_coef,
                     std::array<Array<double>, 3>& um);

}  // namespace floe
