// Global measures of the state (one allreduce each) and the time step.
#include <cmath>
#include <cstdio>

#include "decomposition/comm_clock.hpp"
#include "backend/for_each.hpp"
#include "kernels/faces_k.hpp"
#include "state/simulation.hpp"

namespace floe {

double particle_mass(const Scene& scene, int m) {
  return scene.materials[m].density * scene.h * scene.h * scene.h / scene.flip.particles_per_cell;
}

MaterialTable material_table(const Scene& s) {
  MaterialTable t{};
  for (size_t i = 0; i < s.materials.size() && i < size_t(kMaxMaterials); ++i) {
    t.density[i] = s.materials[i].density;
    t.mass[i] = particle_mass(s, int(i));
    t.buoyancy[i] = s.materials[i].buoyancy;
    t.diffusivity[i] = s.materials[i].diffusivity;
    t.melting_point[i] = s.materials[i].melts ? float(s.materials[i].melting_point) : 3.4e38f;
    t.melts_into[i] = s.materials[i].melts ? s.materials[i].melts_into : int(i);
    t.air[i] = s.materials[i].air ? 1 : 0;
    t.solid[i] = s.materials[i].solid ? 1 : 0;
  }
  t.reference = s.materials.empty() ? 1000.0 : s.materials[0].density;
  return t;
}

double pressure_to_pascals(const Simulation& sim) {
  double rho = sim.materials.reference;
  return sim.report.dt > 0 ? rho * sim.scene.h / sim.report.dt : 0.0;
}

namespace {
/// |v|^2 and |v| of a particle, in double.
FLOE_HD inline double squared_speed(const Vec3f& v) {
  return double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z;
}
FLOE_HD inline double particle_speed(const Vec3f& v) {
  return sqrt(squared_speed(v));
}
}  // namespace

Totals measure(Simulation& sim) {
  const Exec& ex = sim.exec;
  const ParticleView P = sim.particles.view();
  const MaterialTable mt = sim.materials;
  Index n = sim.particles.size();
  double local[5];
  local[0] = double(n);
  local[3] = sim.particles.columns.thermal
                 ? FLOE_SUM(ex, n, p, { return double(P.temperature[p]); })
                 : 0.0;
  local[1] = FLOE_SUM(ex, n, p, { return 0.5 * mt.mass[P.material[p]] * squared_speed(P.v[p]); });
  GridView gv = sim.grid.view;
  const double* frac = sim.grid.fraction.data();
  // A cell a mesh cuts holds its open share of a full cell's volume.
  const double* phi = sim.grid.collider.size() > 0 ? sim.grid.collider.data() : nullptr;
  double cell_volume = gv.h * gv.h * gv.h;
  local[2] = FLOE_SUM(ex, gv.count(), l, {
    int i, j, k;
    gv.ijk(l, i, j, k);
    double share = phi ? cell_open_share(phi[l], gv.h) : 1.0;
    return gv.owned(i, j, k) ? (frac[l] < 1.0 ? frac[l] : 1.0) * share * cell_volume : 0.0;
  });
  // The liquid: every particle that is neither air nor part of a solid body.
  double particle_volume = cell_volume / sim.scene.flip.particles_per_cell;
  local[4] = particle_volume * FLOE_SUM(ex, n, p, {
               int m = P.material[p];
               bool solid = P.body && P.body[p] >= 0 && mt.solid[m];
               return mt.air[m] || solid ? 0.0 : 1.0;
             });
  double lmax[2];
  lmax[0] = FLOE_MAX(ex, n, p, { return particle_speed(P.v[p]); });
  // 1 where any coordinate or component is not finite (NaN compares false).
  lmax[1] = FLOE_MAX(ex, n, p, {
    const Vec3f &x = P.x[p], &v = P.v[p];
    double s = double(x.x) + x.y + x.z + v.x + v.y + v.z;
    return (s - s == 0.0) ? 0.0 : 1.0;
  });
  double global[5], gmax[2];
  MPI_Allreduce(local, global, 5, MPI_DOUBLE, MPI_SUM, sim.dec.comm);
  MPI_Allreduce(lmax, gmax, 2, MPI_DOUBLE, MPI_MAX, sim.dec.comm);
  Totals t;
  t.particles = Index(global[0]);
  t.kinetic_energy = global[1];
  t.filled_volume = global[2];
  t.liquid_volume = global[4];
  t.heat = global[3];
  t.max_speed = gmax[0] < 0 ? 0 : gmax[0];
  t.finite = gmax[1] <= 0 && std::isfinite(t.max_speed);
  return t;
}

namespace {
/// The longest step the open sources allow: their liquid moves on at their
/// speed within the CFL limit, and a rate source lets in at most
/// time.source_share of its cells' volume a step. More, and what enters is
/// crammed into cells the level set counts full at most until the density
/// projection spreads it: a first step of 25 ms let 40 % of the inflow case's
/// source cells in at once and the tank's filled volume fell 1.3 % below its
/// particles'.
double source_dt(const Simulation& sim, double dt) {
  const Scene& s = sim.scene;
  double cell = s.h * s.h * s.h;
  for (std::size_t i = 0; i < s.sources.size(); ++i) {
    const SourceSpec& sp = s.sources[i];
    if (sim.time >= sp.end || sim.time + dt <= sp.start) continue;
    const Vec3& u = sp.velocity;
    double speed = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (speed > 0) dt = std::min(dt, s.time.cfl * s.h / speed);
    double room = double(sim.flow.source_cells[i].size()) * cell;
    if (sp.rate > 0 && room > 0) dt = std::min(dt, s.time.source_share * room / sp.rate);
  }
  return dt;
}
}  // namespace

double choose_dt(Simulation& sim, double until) {
  const ParticleView P = sim.particles.view();
  double local = FLOE_MAX(sim.exec, sim.particles.size(), p, { return particle_speed(P.v[p]); });
  double umax = 0;
  sim.dec.allreduce(&local, &umax, 1, MPI_MAX);
  if (!std::isfinite(umax))
    throw std::runtime_error("non-finite particle velocity at step " + std::to_string(sim.step));
  const Scene& s = sim.scene;
  double g = std::sqrt(s.gravity[0] * s.gravity[0] + s.gravity[1] * s.gravity[1] +
                       s.gravity[2] * s.gravity[2]);
  // The speed a particle can reach within the step adds sqrt(g h) (Bridson 2015).
  double speed = std::max(umax, 0.0) + std::sqrt(g * s.h);
  double dt = speed > 0 ? s.time.cfl * s.h / speed : 1.0 / s.time.fps;
  dt = std::min(dt, source_dt(sim, dt));
  if (s.time.fixed_dt > 0) {
    // A fixed step is split into equal substeps that keep the CFL limit.
    double parts = std::max(std::ceil(s.time.fixed_dt / dt - 1e-9), 1.0);
    if (parts > 1 && !sim.report.dt_split_said && sim.dec.rank == 0)
      std::printf(
          "floe: time.dt = %g s is above the CFL limit (%g s at step %lld): each step "
          "of it is taken in %d substeps, as many as the limit asks from step to step\n",
          s.time.fixed_dt, dt, (long long)sim.step + 1, int(parts));
    sim.report.dt_split_said = sim.report.dt_split_said || parts > 1;
    dt = s.time.fixed_dt / parts;
  }
  double cap = s.time.max_dt > 0 ? s.time.max_dt : 1.0 / s.time.fps;
  dt = std::min(dt, cap);
  double left = until - sim.time;
  if (dt >= left) return left;
  // Avoid a sliver of a step before the frame time.
  if (dt > 0.5 * left) return 0.5 * left;
  return dt;
}

}  // namespace floe
