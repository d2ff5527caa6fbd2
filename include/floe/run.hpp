// The driver: frames, adaptive substeps, diagnostics, output, progress.
#pragma once
#include <string>

#include "floe/pipeline.hpp"
#include "floe/simulation.hpp"

namespace floe {

struct RunOptions {
  std::string out;      // output directory ("" = the scene's)
  bool quiet = false;   // no progress lines
  bool write = true;    // frames and diagnostics files
  Index max_steps = 0;  // stop after this many steps (0 = run every frame)
  bool check = false;   // check the invariants (invariants.hpp) after every step
};

struct RunSummary {
  Index steps = 0;
  double wall_seconds = 0;
  Totals start, end;
  StageClock clock;
  std::vector<Stage> stages;
};

/// \brief Runs the scene's frames (or max_steps steps) from the current state.
RunSummary run(Simulation& sim, const RunOptions& opt);

/// \brief The per-stage time table (max over ranks), as printed at the end of a run.
std::string stage_table(const Simulation& sim, const RunSummary& s);

}  // namespace floe
