// Error measures of a state, for studies of what accuracy costs (floe study).
// Each is collective over the simulation's ranks.
#pragma once
#include <array>

#include "state/simulation.hpp"

namespace floe {

/// \brief RMS over full liquid cells (fraction >= 0.99, off the surface) of
/// p - rho g (H - y), over rho g H: the pressure of a liquid at rest against
/// the hydrostatic one, H the column's liquid height (its volume per area).
/// Gravity along -y; needs the pressure of the last step (report.dt).
double hydrostatic_error(Simulation& sim);

/// \brief The dam-break front: the far side (along +x) of the last column of
/// cells that holds, averaged over z, at least half a cell of liquid [m].
double front_position(Simulation& sim);

/// \brief The angular momentum of every particle about their common centre of
/// mass, sum m (x - x_cm) x v [kg m^2/s]: what a closed system in zero gravity
/// keeps (the spin study's measure).
std::array<double, 3> angular_momentum(Simulation& sim);

}  // namespace floe
