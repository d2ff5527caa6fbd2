// What the frame loop (run.cpp) does after each step and each frame besides
// stepping: the logs, the invariant checks, the progress line, the frames and
// previews. Each is a small observer; run() calls them in order.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "driver/run.hpp"

namespace floe {

class FrameWriter;

/// \brief What the loop knows after one step.
struct StepDone {
  int frame = 0;         // the frame the step belongs to
  double dt = 0;         // s
  double ms = 0;         // wall time of the step
  double wall = 0;       // s since the loop began
  double imbalance = 1;  // particles per rank, max over mean
  Totals totals;
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void step(Simulation& sim, const StepDone& s) {}
  /// After frame `frame` ended (its step counted in s).
  virtual void frame(Simulation& sim, int frame, const StepDone& s) {}
  /// Writes what is held (before checkpoints, on errors, at the end).
  virtual void flush() {}
};

using Observers = std::vector<std::unique_ptr<Observer>>;

/// \brief The observers a run with these options has: diagnostics.csv,
/// bodies.csv and probes.csv under dir (with write; continued when resumed),
/// the invariant checks (check), the caller's after_step, the progress line
/// (unless quiet), and the frames with their previews (writer, when given).
Observers make_observers(Simulation& sim, const RunOptions& opt, const std::string& dir,
                         FrameWriter* writer);

}  // namespace floe
