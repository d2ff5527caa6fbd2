// Shared set-up of the tests: the backend under test and small scenes.
#pragma once
#include <gtest/gtest.h>
#include <mpi.h>

#include <map>
#include <string>

#include "driver/pipeline.hpp"
#include "driver/run.hpp"
#include "model/scene.hpp"
#include "state/simulation.hpp"

namespace floe::test {

/// \brief The backend the suite runs on: FLOE_TEST_BACKEND (cpu, the default, or cuda).
Exec backend();
/// \brief True when the suite was asked for a backend this machine lacks (tests skip).
bool backend_missing();

/// \brief The project's root: $FLOE_SOURCE_DIR, else where it was built from.
std::string source_dir();

int world_rank();
int world_size();

/// \brief A fresh, empty directory under the temporary folder with the same
/// name on every rank (collective).
std::string shared_dir(const std::string& name);

/// \brief An OBJ of the box [x0, x1] x [y0, y1] x [z0, z1], faces outward, in a
/// fresh shared_dir(name) (written by rank 0; collective): its path.
std::string box_obj(const std::string& name, const double x[2], const double y[2],
                    const double z[2]);

/// \brief Run options that write to `dir` and print nothing.
RunOptions quiet_to(const std::string& dir);
/// \brief Run options that write and print nothing, for at most `max_steps` steps
/// (0: every frame of the scene).
RunOptions unwritten(Index max_steps = 0);

/// \brief A scene parsed from text (named test.yaml in its errors), then the `sets`
/// (key=value, as --set).
Scene scene_from(const std::string& yaml, const std::vector<std::string>& sets = {});

/// \brief A block of water flying free at (vx, vy, vz) in zero gravity, clear of the
/// walls of a unit box of 16^3 cells, one frame at 30 fps.
std::string free_block_yaml(double vx, double vy, double vz);

/// \brief The small dam break the MPI and backend comparisons run.
std::string dam_break_yaml(int nx, int ny, int nz);

/// \brief A scene's simulation on the backend under test with its pipeline,
/// stepped by hand.
struct Stepped {
  Simulation sim;
  std::vector<Stage> stages;
  StageClock clock;
  explicit Stepped(const Scene& s);
  explicit Stepped(Simulation&& from);
  /// One step of dt.
  void step(double dt);
  /// One step of the CFL number's dt, no further than time `until`; that dt.
  double step_cfl(double until);
};

/// \brief Gives every particle a swirling, compressive velocity and projects it
/// once (p2g, forces, level set, pressure with time step dt): a field far from
/// divergence-free for the pressure tests.
void project_swirl(Simulation& sim, double dt);

/// \brief A run of `s` (checkpoints on) into dir/a, and a second run from the
/// oldest of its checkpoints into dir/b, both on one OpenMP thread (OpenMP's
/// atomics add in an order that depends on the thread count): a pair that
/// should agree bit for bit. The frame the second started from, too.
struct Restarted {
  Simulation whole, resumed;
  int from_frame = 0;
};
Restarted run_and_restart(const Scene& s, const std::string& dir);

/// \brief Particle positions by id.
using Positions = std::map<long long, Vec3f>;
/// \brief All particles of a run, by id, on rank 0 of its communicator (collective).
Positions collect(Simulation& sim);
/// \brief Largest distance between the same particle in two runs, in cells of
/// width h; -1 if the two hold different particles.
double max_separation(const Positions& a, const Positions& b, double h);

}  // namespace floe::test

#define FLOE_REQUIRE_BACKEND() \
  if (::floe::test::backend_missing()) GTEST_SKIP() << "backend not available here"
