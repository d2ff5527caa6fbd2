#include "driver/observers.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <iomanip>
#include <sstream>

#include "stages/body_sums.hpp"
#include "driver/invariants.hpp"
#include "io/output.hpp"
#include "io/probes.hpp"
#include "io/render.hpp"

namespace floe {

namespace {

/// A CSV log under OUT, kept in memory and written at each flush; a resumed
/// run keeps the file's rows up to its step.
class LogObserver : public Observer {
 public:
  LogObserver(Simulation& sim, const std::string& path, std::string columns, bool resumed)
      : log_(path, sim.dec.rank, std::move(columns)) {
    if (resumed) log_.resume(sim.step);
  }
  void flush() override { log_.flush(); }

 protected:
  DiagnosticsLog log_;
};

/// diagnostics.csv: one row per step (output.hpp lists the columns).
class DiagnosticsObserver : public LogObserver {
 public:
  DiagnosticsObserver(Simulation& sim, const std::string& dir, bool resumed)
      : LogObserver(sim, dir + "/diagnostics.csv", DiagnosticsLog::header(), resumed) {}
  void step(Simulation& sim, const StepDone& s) override {
    const Totals& t = s.totals;
    const Scene& sc = sim.scene;
    double vp = sc.h * sc.h * sc.h / sc.flip.particles_per_cell;  // a particle's volume, m^3
    std::ostringstream r;
    r << std::setprecision(9) << sim.step << ',' << sim.time << ',' << s.dt << ',' << t.particles
      << ',' << t.liquid_volume << ',' << t.kinetic_energy << ',' << sim.report.pressure_iterations
      << ',' << sim.report.pressure_residual << ',' << std::setprecision(4) << s.ms << ','
      << sim.report.melted << ',' << std::setprecision(12) << t.heat << ',' << sim.report.released
      << ',' << std::setprecision(6) << t.max_speed << ',' << std::setprecision(4) << s.imbalance
      << ',' << std::setprecision(9) << t.filled_volume << ',' << sim.report.density_iterations
      << ',' << double(sim.report.emitted) * vp << ',' << double(sim.report.removed) * vp;
    log_.add(r.str());
  }
};

/// bodies.csv: per body per step its members, centre, angular momentum and
/// kinetic energy.
class BodyObserver : public LogObserver {
 public:
  BodyObserver(Simulation& sim, const std::string& dir, bool resumed)
      : LogObserver(sim, dir + "/bodies.csv", DiagnosticsLog::body_header(), resumed) {}
  void step(Simulation& sim, const StepDone&) override {
    std::vector<double> motion = body_motion(sim);
    for (size_t b = 0; b < sim.bodies.size(); ++b) {
      std::ostringstream r;
      const Body& body = sim.bodies[b];
      const double* m = &motion[kMotionSums * b];
      r << std::setprecision(9) << sim.step << ',' << sim.time << ',' << b << ',' << body.members
        << ',' << body.com[0] << ',' << body.com[1] << ',' << body.com[2] << ',' << m[0] << ','
        << m[1] << ',' << m[2] << ',' << m[3];
      log_.add(r.str());
    }
  }
};

/// probes.csv: the scene's probes sampled every step.
class ProbeObserver : public LogObserver {
 public:
  ProbeObserver(Simulation& sim, const std::string& dir, bool resumed)
      : ProbeObserver(sim, dir, resumed, std::make_unique<Probes>(sim)) {}
  void step(Simulation& sim, const StepDone&) override { log_.add(probes_->row(sim)); }

 private:
  ProbeObserver(Simulation& sim, const std::string& dir, bool resumed, std::unique_ptr<Probes> p)
      : LogObserver(sim, dir + "/probes.csv", p->header(), resumed), probes_(std::move(p)) {}
  std::unique_ptr<Probes> probes_;
};

/// --check: the invariants after every step; the first break stops the run.
class InvariantObserver : public Observer {
 public:
  explicit InvariantObserver(Simulation& sim)
      : base_(take_baseline(sim)), rank0_(sim.dec.rank == 0), exceptions_(std::uncaught_exceptions()) {}
  void step(Simulation& sim, const StepDone&) override {
    std::vector<Violation> broken = check_invariants(sim, base_);
    if (broken.empty()) {
      ++held_;
      return;
    }
    std::string text;
    for (const Violation& v : broken) text += (text.empty() ? "" : "; ") + v.message();
    throw std::runtime_error(text);
  }
  /// At the end of a run that ran to its end: what was checked, how often.
  ~InvariantObserver() override {
    if (rank0_ && std::uncaught_exceptions() == exceptions_)
      std::printf("check: every invariant held after each of %lld steps (no NaN; particles and "
                  "mass kept; all in the domain and out of obstacles; energy; rigid motion; no "
                  "fluid inside a rigid body)\n",
                  (long long)held_);
  }

 private:
  Baseline base_;
  bool rank0_;
  int exceptions_;
  long long held_ = 0;
};

/// The caller's hook (studies, tests).
class HookObserver : public Observer {
 public:
  explicit HookObserver(std::function<void(Simulation&)> f) : f_(std::move(f)) {}
  void step(Simulation& sim, const StepDone&) override { f_(sim); }

 private:
  std::function<void(Simulation&)> f_;
};

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  char b[32];
  int t = int(s + 0.5);
  std::snprintf(b, sizeof b, "%d:%02d:%02d", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

/// Progress with an ETA: a rewritten line on a terminal, one line per frame in a log.
class ProgressObserver : public Observer {
 public:
  void step(Simulation& sim, const StepDone& s) override {
    if (tty_) show(sim, s);
  }
  void frame(Simulation& sim, int, const StepDone& s) override { show(sim, s); }

 private:
  void show(const Simulation& sim, const StepDone& s) const {
    if (sim.dec.rank != 0) return;
    double t_total = sim.scene.time.frames / sim.scene.time.fps;
    double eta = sim.time > 0 ? s.wall * (t_total - sim.time) / sim.time : -1;
    char line[200];
    std::snprintf(line, sizeof line, "frame %d/%d  t = %.4f s  step %lld  %.1f ms/step  ETA %s",
                  s.frame, sim.scene.time.frames, sim.time, (long long)sim.step, s.ms,
                  clock_text(eta).c_str());
    if (tty_)
      std::fprintf(stderr, "\r%-90s", line);
    else
      std::fprintf(stdout, "%s\n", line);
    std::fflush(tty_ ? stderr : stdout);
  }
  bool tty_ = isatty(STDERR_FILENO);
};

/// The particle frames every output.every frames, and OUT/preview.png every
/// `preview` written frames.
class FrameObserver : public Observer {
 public:
  FrameObserver(FrameWriter& w, std::string dir, int preview)
      : writer_(w), dir_(std::move(dir)), preview_(preview) {}
  void frame(Simulation& sim, int frame, const StepDone&) override {
    int every = sim.scene.output.every;
    if (frame % every != 0) return;
    writer_.write(sim, frame);
    if (preview_ <= 0 || (frame / every) % preview_ != 0) return;
    writer_.wait();
    if (sim.dec.rank == 0)
      write_png(dir_ + "/preview.png",
                render_frame(writer_.frame_path(frame), dir_, RenderOptions{}));
  }

 private:
  FrameWriter& writer_;
  std::string dir_;
  int preview_;
};

}  // namespace

Observers make_observers(Simulation& sim, const RunOptions& opt, const std::string& dir,
                         FrameWriter* writer) {
  Observers o;
  if (opt.write) {
    o.push_back(std::make_unique<DiagnosticsObserver>(sim, dir, opt.resumed));
    if (!sim.bodies.empty()) o.push_back(std::make_unique<BodyObserver>(sim, dir, opt.resumed));
    if (!sim.scene.probes.empty())
      o.push_back(std::make_unique<ProbeObserver>(sim, dir, opt.resumed));
  }
  if (opt.check) o.push_back(std::make_unique<InvariantObserver>(sim));
  if (opt.after_step) o.push_back(std::make_unique<HookObserver>(opt.after_step));
  if (writer && opt.frames) o.push_back(std::make_unique<FrameObserver>(*writer, dir, opt.preview));
  if (!opt.quiet) o.push_back(std::make_unique<ProgressObserver>());
  return o;
}

}  // namespace floe
