// The substep as an explicit, ordered list of stages built once from the scene.
// A stage the scene does not call for is not in the list.
#pragma once
#include <string>
#include <vector>

#include "state/simulation.hpp"

namespace floe {

struct Stage {
  const char* name;
  const char* paper;  // where the method comes from
  void (*run)(Simulation&, double);
};

/// \brief The stages of one substep, in order, for this scene on `ranks` ranks.
std::vector<Stage> build_pipeline(const Scene& scene, int ranks);

/// \brief Wall seconds spent in each stage, summed over steps (rank-local).
struct StageClock {
  std::vector<double> seconds;
  std::vector<double> halo;  // of which in halo rounds (waiting for the neighbours included)
  // What each stage's halo rounds sent from this rank: rounds and bytes
  // (issue 44's counts, stage by stage).
  std::vector<double> rounds, bytes;
  // The stage in which the backend's memory peak (memory::peak_bytes) was
  // last raised; "setup" while no stage has raised it.
  std::string peak_stage = "setup";
  double total() const;
};

/// \brief Runs every stage once with step dt, timing each (synchronising the device).
void run_substep(Simulation& sim, const std::vector<Stage>& stages, double dt, StageClock& clock);

}  // namespace floe
