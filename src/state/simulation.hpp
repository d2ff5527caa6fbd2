// The state of a run on one rank: scene, backend, decomposition, grid,
// particles, and the clock. Stages (stages.hpp) read and change it.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "decomposition/decomposition.hpp"
#include "decomposition/halo.hpp"
#include "model/bodies.hpp"
#include "model/grid.hpp"
#include "model/particles.hpp"
#include "model/scene.hpp"
#include "kernels/materials_k.hpp"

namespace floe {

class CellSolver;
class PressureSolver;

/// \brief What the last step's stages did, for the diagnostics.
struct StepReport {
  int pressure_iterations = 0;
  double pressure_residual = 0;  // relative, unpreconditioned
  bool pressure_converged = true;
  int density_iterations = 0;  // the density projection's solve (0 without it)
  long long density_failures = 0;  // its solves that did not converge, so far
  bool density_shifted = false;    // it moved the particles this step (APIC's g2p reads it)
  Index migrated = 0;
  long long melted = 0;        // particles melted so far (Sec. 5.3)
  long long released = 0;      // immiscible particles released so far (Sec. 6, Alg. 2)
  long long emitted = 0;       // particles the sources let in so far (emit)
  long long removed = 0;       // particles that left through open faces and sinks so far (drain)
  double dt = 0;               // the last step's (to turn the scaled pressure into Pa)
  bool dt_split_said = false;  // a fixed time.dt above the CFL limit was said to be split
  // What a stage has to tell the user (stages write no output): the driver
  // prints them on rank 0 after the step and clears them.
  std::vector<std::string> notes;
};

/// \brief A source's hold on one cell: the source and the cell's place in its list.
struct SourceCover {
  int source;
  long long ordinal;
};

/// \brief Which box of cells a cached list was built for (GridView's lo and hi;
/// the default, hi below lo, is no box: the first step builds the list).
struct BoxKey {
  int lo[3] = {0, 0, 0}, hi[3] = {-1, -1, -1};
  bool same(const GridView& v) const {
    for (int a = 0; a < 3; ++a)
      if (lo[a] != v.lo[a] || hi[a] != v.hi[a]) return false;
    return true;
  }
  void set(const GridView& v) {
    for (int a = 0; a < 3; ++a) lo[a] = v.lo[a], hi[a] = v.hi[a];
  }
};

/// \brief The owned cells of the active sources, built again only when a
/// source opens or closes or the rank's box moves (emit.cpp): local index,
/// global cell, every active source that covers it in scene order (each lets
/// in its own share there; the cell's liquid takes the last one's velocity),
/// and on the backend that last source and a mark over the grid's extent (1 +
/// the cell's entry, 0 elsewhere).
struct SourceCells {
  std::vector<char> active;  // the sources open when it was built
  BoxKey box;
  std::vector<Index> local;
  std::vector<std::int64_t> global;
  std::vector<std::vector<SourceCover>> covers;
  Array<int> last, mark;
};

/// \brief What sources and sinks keep between steps (emit.cpp, drain.cpp).
struct FlowState {
  // The global cells (k n_y + j) n_x + i each source and sink covers, ascending:
  // those whose centre lies in its shape, inside the domain, out of obstacles.
  std::vector<std::vector<std::int64_t>> source_cells, sink_cells;
  std::vector<double> owed;  // a rate source's share of a particle not yet let in
  SourceCells sources;       // this rank's cells of the open sources
  Array<int> sink_mark;      // 1 in the extent's cells a sink covers (drain)
  BoxKey sink_box;           // the box sink_mark was made for
  bool capped_said = false;  // a source's rate was held to what a cell takes (said once)
};

struct Simulation {
  Scene scene;
  MaterialTable materials;  // material_table(scene), for kernels: built once with the state
  Exec exec;
  Decomposition dec;
  MacGrid grid;
  Halo halo;
  ParticleSet particles;
  std::vector<Body> bodies;                  // every body of the scene, on every rank
  std::unique_ptr<PressureSolver> pressure;  // mgpcg or PETSc (pressure_solver.hpp)
  std::unique_ptr<CellSolver> heat;          // when the scene has heat
  double time = 0;
  std::int64_t step = 0;
  int frame = 0;
  int recuts = 0;  // times the cut planes moved (balance.hpp), the start's included
  StepReport report;
  FlowState flow;  // with sources or sinks

  Simulation();
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;
};

/// \brief The pressure (and heat) solvers for the scene on the current boxes.
void make_solvers(Simulation& sim);

/// \brief Mass of one particle of material m [kg].
double particle_mass(const Scene& scene, int m);
/// \brief Densities and particle masses of the scene's materials, for kernels;
/// the reference density is the first material's.
MaterialTable material_table(const Scene& scene);

/// \brief Pascals per unit of the grid's scaled pressure P = p dt / (rho_ref h),
/// from the last step's dt (0 before the first step).
double pressure_to_pascals(const Simulation& sim);

/// \brief The time step: CFL on the largest particle speed (one allreduce),
/// capped by max_dt and by the time left to `until`.
double choose_dt(Simulation& sim, double until);

/// \brief Global sums of the run's monitored quantities.
struct Totals {
  Index particles = 0;
  double liquid_volume = 0;   // m^3, the liquid particles' (mass over density: h^3 / ppc each)
  double filled_volume = 0;   // m^3, the cells the liquid and solids fill (fraction capped at 1):
                              // falls as FLIP bunches particles, reads low on a full box
                              // (the bunching of the seeding jitter)
  double kinetic_energy = 0;  // J
  double max_speed = 0;       // m/s
  double heat = 0;            // sum of particle temperatures (equal heat capacities)
  bool finite = true;         // no NaN or Inf in positions and velocities
};
Totals measure(Simulation& sim);

}  // namespace floe
