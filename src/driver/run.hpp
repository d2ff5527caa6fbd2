// The driver: frames, adaptive substeps, diagnostics, output, progress.
#pragma once
#include <functional>
#include <string>

#include "driver/pipeline.hpp"
#include "state/simulation.hpp"

namespace floe {

struct RunOptions {
  std::string out;       // output directory ("" = the scene's)
  bool quiet = false;    // no progress lines
  bool write = true;     // frames and diagnostics files
  bool frames = true;    // with write: the particle frames too (off: logs only, for benchmarks)
  Index max_steps = 0;   // stop after this many steps (0 = run every frame)
  bool check = false;    // check the invariants (invariants.hpp) after every step
  bool resumed = false;  // the state came from a checkpoint: keep the logs and frames so far
  std::function<void(Simulation&)> after_step;  // called after every step (studies, tests)
  int preview = 0;  // every N written frames, OUT/preview.png shows the newest (0: none)
};

struct RunSummary {
  Index steps = 0;
  double wall_seconds = 0;
  Totals start, end;
  StageClock clock;
  std::vector<Stage> stages;
  int frames_written = 0;         // frames this run wrote (rank 0's clocks):
  double frame_seconds = 0;       // the seconds the writes took,
  double frame_wait_seconds = 0;  // and those the step loop spent on them (copies, waits)
  bool frames_in_background = false;
  int stopped_by = 0;      // the signal that stopped the run (a checkpoint was written)
  std::string checkpoint;  // the last checkpoint written, if any
};

/// \brief Asks a running run() to finish its step, write a checkpoint and
/// return (safe to call from a signal handler; SIGTERM and SIGINT in main).
void request_stop(int signal);

/// \brief Runs the scene's frames (or max_steps steps) from the current state.
RunSummary run(Simulation& sim, const RunOptions& opt);

/// \brief The per-stage time table (max over ranks), as printed at the end of a run.
std::string stage_table(Simulation& sim, const RunSummary& s);

}  // namespace floe
