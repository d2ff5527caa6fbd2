#include "driver/pipeline.hpp"

#include <mpi.h>

#include "decomposition/comm_clock.hpp"
#include "stages/stages.hpp"

namespace floe {

std::vector<Stage> build_pipeline(const Scene& scene, int ranks) {
  std::vector<Stage> s;
  // First: every later stage sees the obstacles where they are this step.
  if (scene.obstacles_move()) s.push_back({"move_obstacles", "- (motion)", move_obstacles});
  if (ranks > 1) s.push_back({"migrate", "-", migrate});
  // After migrate: a source counts the particles in the cells its rank owns.
  if (!scene.sources.empty()) s.push_back({"emit", "- (sources)", emit});
  s.push_back({"sort_particles", "-", sort_particles});
  // The air's pressure (two-phase) is not predicted.
  if (scene.flip.predict_pressure && scene.air < 0)
    s.push_back({"predict_pressure", "- (second-order split)", predict_pressure});
  s.push_back({"p2g", "Alg. 1 l.4", p2g});
  if (scene.air >= 0) s.push_back({"p2g_air", "Sec. 3.1 (MultiFLIP)", p2g_air});
  s.push_back({"apply_forces", "Sec. 7.2.3", apply_forces});
  s.push_back({"build_level_set", "Alg. 1 l.5", mark_level_set});  // p2g splats its fraction
  if (scene.flip.density_projection > 0)
    s.push_back({"project_density", "- (Kugelstadt 2021)", project_density});
  s.push_back({"project_pressure", "Sec. 3.1", project_pressure});
  s.push_back({"extrapolate_velocity", "-", extrapolate_velocity});
  s.push_back({"g2p_advect", "Eq. 3, Alg. 1 l.1", g2p_advect});
  bool solids = false, immiscible = false;
  for (const BodySpec& b : scene.bodies) {
    solids = solids || scene.materials[b.material].solid;
    immiscible = immiscible || scene.materials[b.material].immiscible;
  }
  if (!scene.bodies.empty()) s.push_back({"shape_match", "Eqs. 8-16", shape_match});
  if (solids) {
    s.push_back({"virtual_boundary", "Eqs. 17-18", virtual_boundary});
    // Contact needs something that flows: free fluid, air or an immiscible liquid.
    if (!scene.fluids.empty() || immiscible || scene.air >= 0)
      s.push_back({"prevent_penetration", "Eqs. 19-20", prevent_penetration});
  }
  if (scene.heat.on) s.push_back({"diffuse_heat", "Eq. 21", diffuse_heat});
  bool melts = false;
  for (const Material& m : scene.materials) melts = melts || m.melts;
  if (melts && !scene.bodies.empty()) s.push_back({"melt", "Sec. 5.3", melt});
  if (immiscible) s.push_back({"release_immiscible", "Sec. 6, Alg. 2", release_immiscible});
  // Last: after every stage that moves the free liquid.
  if (scene.drains()) s.push_back({"drain", "- (open faces, sinks)", drain});
  return s;
}

double StageClock::total() const {
  double t = 0;
  for (double x : seconds) t += x;
  return t;
}

void run_substep(Simulation& sim, const std::vector<Stage>& stages, double dt, StageClock& clock) {
  clock.seconds.resize(stages.size(), 0.0);
  clock.halo.resize(stages.size(), 0.0);
  clock.rounds.resize(stages.size(), 0.0);
  clock.bytes.resize(stages.size(), 0.0);
  const comm::Clock& sent = *sim.dec.clock;
  for (size_t i = 0; i < stages.size(); ++i) {
    double t0 = MPI_Wtime(), h0 = sent.seconds[comm::kHalo];
    long long r0 = sent.calls[comm::kHalo], b0 = sent.halo_bytes;
    std::size_t peak = memory::peak_bytes(sim.exec.backend);
    stages[i].run(sim, dt);
    synchronize(sim.exec);
    if (memory::peak_bytes(sim.exec.backend) > peak) clock.peak_stage = stages[i].name;
    clock.seconds[i] += MPI_Wtime() - t0;
    clock.halo[i] += sent.seconds[comm::kHalo] - h0;
    clock.rounds[i] += double(sent.calls[comm::kHalo] - r0);
    clock.bytes[i] += double(sent.halo_bytes - b0);
  }
  sim.time += dt;
  sim.report.dt = dt;
  ++sim.step;
}

}  // namespace floe
