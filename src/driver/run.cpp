#include "driver/run.hpp"

#include <unistd.h>

#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "setup/rebalance.hpp"
#include "io/checkpoint.hpp"
#include "decomposition/comm_clock.hpp"
#include "driver/observers.hpp"
#include "io/output.hpp"
#include "io/output_lock.hpp"
#include "stages/stages.hpp"

namespace floe {

namespace {

/// One substep; when the pressure solve fails (before any particle has moved),
/// the step is tried again with half the time step, up to three times, and
/// each retry is logged. The clock only advances by the step that succeeded.
void substep_with_retries(Simulation& sim, const std::vector<Stage>& stages, double& dt,
                          StageClock& clock) {
  for (int attempt = 0;; ++attempt) {
    try {
      run_substep(sim, stages, dt, clock);
      return;
    } catch (const SolveFailure& e) {
      if (attempt == 3)
        throw SolveFailure(std::string(e.what()) + "; still failing after 3 retries with dt " +
                           "halved down to " + std::to_string(dt) + " s");
      if (sim.dec.rank == 0)
        std::fprintf(stderr, "floe: %s; retrying step %lld with dt %.3g s\n", e.what(),
                     (long long)sim.step + 1, 0.5 * dt);
      dt *= 0.5;
    }
  }
}

/// Before a step of `dt`: moves the cut planes (domain.balance) when the busiest
/// rank would hold more than `above` times the mean particles at its end, were
/// the particles to move at their velocities, or when the step opens a frame
/// after every `every`-th (`periodic`). Looking a step ahead keeps the ratio the
/// step ends with within `above`; deciding from the state alone (no history)
/// lets a restart decide the same.
void recut_if_due(Simulation& sim, bool periodic, double dt) {
  if (sim.dec.size == 1) return;
  if (periodic) {
    rebalance(sim, dt);
    return;
  }
  // No rank can hold more than all the particles, `size` times the mean: an
  // `above` that high turns the trigger off, and the count a step ahead with it.
  if (sim.scene.balance.above >= sim.dec.size) return;
  if (particle_imbalance(sim.exec, sim.dec, sim.particles, sim.scene.h, sim.dec.dims,
                         sim.dec.counts, dt) > sim.scene.balance.above)
    rebalance(sim, dt);
}

}  // namespace

std::string stage_table(Simulation& sim, const RunSummary& s) {
  // Per stage the slowest rank's time (what the step waits for) and the mean
  // rank's: where they part, the ranks' work is uneven.
  // A run that took no step (a restart of a finished run) has timed no stage:
  // every stage's row reads zero.
  std::vector<double> secs = s.clock.seconds, halo = s.clock.halo;
  std::vector<double> rounds = s.clock.rounds, bytes = s.clock.bytes;
  secs.resize(s.stages.size(), 0.0), halo.resize(s.stages.size(), 0.0);
  rounds.resize(s.stages.size(), 0.0), bytes.resize(s.stages.size(), 0.0);
  std::vector<double> mx(secs.size()), sum(secs.size());
  MPI_Reduce(secs.data(), mx.data(), int(mx.size()), MPI_DOUBLE, MPI_MAX, 0, sim.dec.comm);
  MPI_Reduce(secs.data(), sum.data(), int(sum.size()), MPI_DOUBLE, MPI_SUM, 0, sim.dec.comm);
  double total = 0;
  for (double x : mx) total += x;
  double per = s.steps ? 1e3 / s.steps : 0.0;
  std::ostringstream t;
  t << "stage                    paper                mean rank   ms/step      share\n";
  for (size_t i = 0; i < s.stages.size(); ++i) {
    char row[160];
    std::snprintf(row, sizeof row, "%-24s %-20s %9.3f %9.3f %9.1f %%\n", s.stages[i].name,
                  s.stages[i].paper, per * sum[i] / sim.dec.size, per * mx[i],
                  total > 0 ? 100 * mx[i] / total : 0.0);
    t << row;
  }
  char row[400];
  std::snprintf(row, sizeof row, "%-24s %-20s %9s %9.3f\n", "step (sum of stages)", "", "",
                s.steps ? 1e3 * total / s.steps : 0.0);
  t << row;
  // Inside the stages: what the slowest rank spent communicating.
  const comm::Clock& clock = *sim.dec.clock;
  // The slowest rank's halo holds its waits for slower neighbours too; the
  // least of the ranks' is nearer what the exchanges themselves cost.
  double cm[comm::kKinds], least = 0;
  MPI_Reduce(clock.seconds, cm, comm::kKinds, MPI_DOUBLE, MPI_MAX, 0, sim.dec.comm);
  MPI_Reduce(&clock.seconds[comm::kHalo], &least, 1, MPI_DOUBLE, MPI_MIN, 0, sim.dec.comm);
  long long sent[2] = {clock.halo_bytes, clock.halo_messages}, most[2] = {0, 0};
  MPI_Reduce(sent, most, 2, MPI_LONG_LONG, MPI_MAX, 0, sim.dec.comm);
  double steps = s.steps ? 1.0 / s.steps : 0.0;
  std::snprintf(row, sizeof row,
                "%-24s %-20s %9s %9.3f   (%.0f rounds per step; the busiest rank sent %.3f MB "
                "in %.0f messages a step; the rank that waited least %.3f ms)\n"
                "%-24s %-20s %9s %9.3f   (%.0f per step)\n",
                "  of which halo", "", "", 1e3 * cm[0] * steps, clock.calls[comm::kHalo] * steps,
                1e-6 * double(most[0]) * steps, double(most[1]) * steps, 1e3 * least * steps,
                "  of which allreduce", "",
                "", 1e3 * cm[1] * steps, clock.calls[comm::kAllreduce] * steps);
  t << row;
  if (sim.dec.size > 1) {
    // Where the halo time falls, stage by stage (the mean rank's ms/step).
    std::vector<double> hs(halo.size());
    MPI_Reduce(halo.data(), hs.data(), int(hs.size()), MPI_DOUBLE, MPI_SUM, 0, sim.dec.comm);
    std::string line = "halo by stage (mean rank, ms/step):";
    for (size_t i = 0; i < hs.size() && i < s.stages.size(); ++i) {
      if (!(hs[i] > 0)) continue;
      char part[96];
      std::snprintf(part, sizeof part, " %s %.3f", s.stages[i].name, per * hs[i] / sim.dec.size);
      line += part;
    }
    t << line << "\n";
    // What each stage sends: its rounds (the same on every rank) and the
    // busiest rank's bytes, per step.
    std::vector<double> bm(bytes.size());
    MPI_Reduce(bytes.data(), bm.data(), int(bm.size()), MPI_DOUBLE, MPI_MAX, 0, sim.dec.comm);
    line = "halo by stage (rounds, busiest rank's MB, per step):";
    for (size_t i = 0; i < bm.size(); ++i) {
      if (!(rounds[i] > 0)) continue;
      char part[96];
      std::snprintf(part, sizeof part, " %s %.1f / %.3f", s.stages[i].name, rounds[i] * steps,
                    1e-6 * bm[i] * steps);
      line += part;
    }
    t << line << "\n";
    RankBalance b = rank_balance(sim.dec, sim.particles.size());
    std::snprintf(row, sizeof row,
                  "balance: particles per rank max/mean %.2f (%.0f of %.0f), cells %.2f; "
                  "cut planes moved %d times; rank grid %d x %d x %d at the end\n",
                  b.particle_ratio(), b.particles_max, b.particles_mean, b.cell_ratio(), sim.recuts,
                  sim.dec.dims[0], sim.dec.dims[1], sim.dec.dims[2]);
    t << row;
  }
  return t.str();
}

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

/// When checkpoints fall due: every N frames, every T minutes of wall time
/// (rank 0's clock decides), on a signal; all ranks agree in one allreduce.
struct CheckpointClock {
  const OutputSettings& out;
  double last = MPI_Wtime();

  /// {signal, time is up} agreed over the ranks.
  std::array<int, 2> poll(const Simulation& sim) {
    int local[2] = {int(g_stop_signal), 0}, global[2];
    if (sim.dec.rank == 0 && out.checkpoint_minutes > 0)
      local[1] = MPI_Wtime() - last > 60.0 * out.checkpoint_minutes;
    MPI_Allreduce(local, global, 2, MPI_INT, MPI_MAX, sim.dec.comm);
    return {global[0], global[1]};
  }
  bool frame_due(int frame) const {
    return out.checkpoint_every > 0 && frame % out.checkpoint_every == 0;
  }
};

}  // namespace

void request_stop(int signal) {
  g_stop_signal = signal;
}

namespace {

/// One step with its retries; a solve that still fails leaves the last good
/// state, written as a checkpoint when the run writes.
void step_or_stop(Simulation& sim, RunSummary& sum, double& dt, bool write,
                  const std::function<void()>& checkpoint, Observers& obs) {
  try {
    substep_with_retries(sim, sum.stages, dt, sum.clock);
  } catch (const SolveFailure& e) {
    // The failed step moved no particle: the state is the last good one.
    for (auto& o : obs) o->flush();
    if (write) checkpoint();
    throw std::runtime_error(std::string(e.what()) +
                             (write ? "; the state before it is in " + sum.checkpoint : ""));
  }
}

/// The observers after a step; whatever one of them throws (a broken
/// invariant), the logs are written first.
void observe_step(Simulation& sim, Observers& obs, const StepDone& done) {
  for (const std::string& note : sim.report.notes)
    if (sim.dec.rank == 0) std::fprintf(stderr, "%s\n", note.c_str());
  sim.report.notes.clear();
  try {
    for (auto& o : obs) o->step(sim, done);
  } catch (...) {
    for (auto& o : obs) o->flush();
    throw;
  }
}

void finish(Simulation& sim, RunSummary& sum, FrameWriter* writer, double wall0, bool quiet) {
  if (writer) {
    writer->wait();
    sum.frames_written = writer->frames();
    sum.frame_seconds = writer->writing();
    sum.frame_wait_seconds = writer->waited();
    sum.frames_in_background = writer->background();
  }
  sum.wall_seconds = MPI_Wtime() - wall0;
  sum.end = measure(sim);
  if (sim.dec.rank == 0 && !quiet && isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
}

}  // namespace

RunSummary run(Simulation& sim, const RunOptions& opt) {
  RunSummary sum;
  sum.stages = build_pipeline(sim.scene, sim.dec.size);
  sim.dec.clock->reset();
  std::string dir = opt.out.empty() ? sim.scene.output.directory : opt.out;
  // One run a folder: a second one is refused before it writes anything.
  std::unique_ptr<OutputLock> lock;
  if (opt.write) lock = std::make_unique<OutputLock>(dir, sim.dec.comm);
  std::unique_ptr<FrameWriter> writer;
  if (opt.write) {
    writer = std::make_unique<FrameWriter>(sim, dir);
    if (opt.resumed) writer->resume(sim.frame);
    if (sim.frame == 0 && !opt.resumed && opt.frames) writer->write(sim, 0);
  }
  Observers obs = make_observers(sim, opt, dir, writer.get());
  auto flush = [&] {
    for (auto& o : obs) o->flush();
  };
  CheckpointClock ckpt{sim.scene.output};
  std::function<void()> checkpoint = [&] {
    if (writer) writer->wait();  // HDF5 takes one caller at a time
    write_checkpoint(sim, dir, sim.scene.output.checkpoint_keep);
    sum.checkpoint = checkpoint_path(dir, sim.step);
    ckpt.last = MPI_Wtime();
  };
  sum.start = measure(sim);
  double wall0 = MPI_Wtime();
  bool stop = false;
  StepDone done;
  for (int frame = sim.frame + 1; frame <= sim.scene.time.frames && !stop; ++frame) {
    const double t_end = frame / sim.scene.time.fps;
    const int every = sim.scene.balance.every;
    bool periodic = every > 0 && frame > 1 && (frame - 1) % every == 0;
    while (sim.time < t_end - 1e-12 * t_end) {
      // The step's dt does not depend on the cut (a max over all particles).
      double dt = choose_dt(sim, t_end);
      recut_if_due(sim, periodic, dt);
      periodic = false;
      double t0 = MPI_Wtime();
      step_or_stop(sim, sum, dt, opt.write, checkpoint, obs);
      ++sum.steps;
      done = StepDone{frame,
                      dt,
                      1e3 * (MPI_Wtime() - t0),
                      MPI_Wtime() - wall0,
                      rank_balance(sim.dec, sim.particles.size()).particle_ratio(),
                      measure(sim)};
      if (!done.totals.finite)
        throw std::runtime_error("NaN or Inf in the particles after step " +
                                 std::to_string(sim.step));
      observe_step(sim, obs, done);
      std::array<int, 2> due = opt.write ? ckpt.poll(sim) : std::array<int, 2>{0, 0};
      if (due[0] || due[1]) flush(), checkpoint();
      sum.stopped_by = due[0];
      stop = due[0] || (opt.max_steps > 0 && sum.steps >= opt.max_steps);
      if (stop) break;
    }
    if (stop) break;
    sim.frame = frame;
    for (auto& o : obs) o->frame(sim, frame, done);
    flush();
    if (opt.write && ckpt.frame_due(frame)) checkpoint();
  }
  flush();
  finish(sim, sum, writer.get(), wall0, opt.quiet);
  return sum;
}

}  // namespace floe
