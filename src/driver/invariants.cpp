// The invariants of src/driver/invariants.hpp, on host copies of the
// particles (a checking mode, not a hot path).
#include "driver/invariants.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "kernels/obstacles_k.hpp"
#include "state/make_grid.hpp"

namespace floe {

namespace {

/// Potential per unit mass of material m at x: -(1 - b) g.x, zero at the
/// domain's lowest corner.
struct Potential {
  double g[3];
  double floor = 0;
  explicit Potential(const Scene& s) {
    for (int a = 0; a < 3; ++a) g[a] = s.gravity[a];
    // The lowest corner along g is where -g.x is least.
    for (int a = 0; a < 3; ++a) floor += std::min(0.0, -g[a] * s.size[a]);
  }
  double at(const Vec3f& x, double buoyancy) const {
    return (1.0 - buoyancy) * (-(g[0] * x.x + g[1] * x.y + g[2] * x.z) - floor);
  }
};

double sum_all(const Simulation& sim, double local) {
  double global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, sim.dec.comm);
  return global;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/// Particles per material, over all ranks.
std::vector<long long> count_by_material(Simulation& sim, const HostParticles& hp) {
  std::vector<long long> local(sim.scene.materials.size(), 0), global(local.size());
  for (int m : hp.material) ++local[m];
  MPI_Allreduce(local.data(), global.data(), int(local.size()), MPI_LONG_LONG, MPI_SUM,
                sim.dec.comm);
  return global;
}

/// Checks that look at one particle at a time: finite, in the domain, out of
/// obstacles. The first failure on this rank, or "".
void check_particles(const Simulation& sim, const HostParticles& hp, const Margins& mg,
                     std::vector<Violation>& out) {
  const Scene& s = sim.scene;
  ObstacleList obs = obstacle_list(s);
  double depth = mg.obstacle * s.h;
  std::vector<double> phi = sim.grid.collider.to_host();  // the static meshes
  ColliderField col{phi.empty() ? nullptr : phi.data(), sim.grid.view};
  std::string finite, domain, obstacle;
  for (size_t p = 0; p < hp.x.size(); ++p) {
    const Vec3f &x = hp.x[p], &v = hp.v[p];
    double q[3] = {x.x, x.y, x.z};
    if (finite.empty() && !(std::isfinite(x.x + x.y + x.z) && std::isfinite(v.x + v.y + v.z)))
      finite = "particle " + std::to_string(hp.id[p]) + " is not finite";
    for (int a = 0; a < 3 && domain.empty(); ++a)
      if (!(q[a] >= 0 && q[a] <= s.size[a]))
        domain = "particle " + std::to_string(hp.id[p]) +
                 (hp.body[p] >= 0 ? " of body " + std::to_string(hp.body[p]) : std::string()) +
                 " at " + fmt(q[a]) + " m on axis " +
                 std::to_string(a);
    for (int o = 0; o < obs.n && obstacle.empty(); ++o) {
      double in[3] = {q[0], q[1], q[2]};
      bool deep = true;
      for (int a = 0; a < 3; ++a)
        deep = deep && in[a] > obs.lo[o][a] + depth && in[a] < obs.hi[o][a] - depth;
      if (deep)
        obstacle = "particle " + std::to_string(hp.id[p]) + " inside obstacle " + std::to_string(o);
    }
    double grad[3];
    if (col.phi && obstacle.empty() && col.at(q, grad) < -depth)
      obstacle = "particle " + std::to_string(hp.id[p]) + " " + fmt(-col.at(q, grad) / s.h) +
                 " cells inside a mesh obstacle";
  }
  auto add = [&](const char* name, const std::string& d) {
    if (!d.empty()) out.push_back({name, sim.step, sim.dec.rank, d});
  };
  add("finite", finite);
  add("inside the domain", domain);
  add("out of static obstacles", obstacle);
}

/// Inside the shape by more than d along every axis direction.
bool deep_inside(const Shape& s, const Vec3& q, double d) {
  if (!s.contains(q)) return false;
  for (int a = 0; a < 3; ++a)
    for (double sign : {-1.0, 1.0}) {
      Vec3 t = q;
      t[a] += sign * d;
      if (!s.contains(t)) return false;
    }
  return true;
}

}  // namespace

RigidState rigid_state(Simulation& sim, double inside_spacings) {
  HostParticles hp = to_host(sim.particles);
  int nb = int(sim.bodies.size());
  std::vector<double> local(4 * nb, 0.0), global(4 * nb);
  double spacing = sim.scene.particle_spacing();
  for (size_t p = 0; p < hp.x.size(); ++p) {
    for (int b = 0; b < nb; ++b) {
      const Body& body = sim.bodies[b];
      const Material& m = sim.scene.materials[body.material];
      if (!is_rigid(body, m) || body.members == 0) continue;
      double d[3] = {hp.x[p].x - body.com[0], hp.x[p].y - body.com[1], hp.x[p].z - body.com[2]};
      const double* R = body.rotation;
      // Every particle of a rigid body is on its rigid motion: contact moves
      // the body as a whole (virtual_boundary). Fluid may sit in the band of
      // Eq. 17 beside the walls, where the body's volume reaches past its
      // particles. (a slack above float rounding: positions are stored in float)
      double band = (m.shrink + 1e-4) * sim.scene.h;
      bool at_wall = false;
      for (int a = 0; a < 3; ++a) {
        double c = (&hp.x[p].x)[a];
        at_wall = at_wall || c <= band || c >= sim.scene.size[a] - band;
      }
      if (hp.body[p] == b) {
        const Vec3f& q = hp.rest[p];
        double e2 = 0;
        for (int r = 0; r < 3; ++r) {
          double goal = R[3 * r] * q.x + R[3 * r + 1] * q.y + R[3 * r + 2] * q.z;
          e2 += (d[r] - goal) * (d[r] - goal);
        }
        local[4 * b] += e2, local[4 * b + 1] += 1;
        local[4 * b + 3] += double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z;
      } else if (hp.body[p] < 0 && !at_wall && body.members == body.seeded &&
                 body.shape.kind != ShapeKind::mesh) {
        Vec3 rest;  // into the rest frame: q = R^T (x - c) + x_cm^0
        for (int r = 0; r < 3; ++r)
          rest[r] = R[r] * d[0] + R[3 + r] * d[1] + R[6 + r] * d[2] + body.rest_com[r];
        local[4 * b + 2] += deep_inside(body.shape, rest, inside_spacings * spacing) ? 1 : 0;
      }
    }
  }
  MPI_Allreduce(local.data(), global.data(), 4 * nb, MPI_DOUBLE, MPI_SUM, sim.dec.comm);
  RigidState st;
  for (int b = 0; b < nb; ++b) {
    double n = global[4 * b + 1];
    st.rms_cells.push_back(n > 0 ? std::sqrt(global[4 * b] / n) / sim.scene.h : 0.0);
    // Twice the radius of gyration: a cube's edge.
    st.size_cells.push_back(n > 0 ? 2 * std::sqrt(global[4 * b + 3] / n) / sim.scene.h : 0.0);
    st.fluid_inside.push_back((long long)global[4 * b + 2]);
  }
  return st;
}

namespace {

/// Rigid bodies: on their rigid motion, and no fluid inside.
void check_rigid(Simulation& sim, const Margins& mg, std::vector<Violation>& out) {
  RigidState st = rigid_state(sim, mg.inside);
  // Positions are floats: a body's rigid motion holds to a few of their steps at
  // the domain's far side, whatever its size (a one-particle body has none).
  double cells = std::max({sim.grid.view.n[0], sim.grid.view.n[1], sim.grid.view.n[2]});
  double rounding = 8 * std::numeric_limits<float>::epsilon() * cells;
  for (size_t b = 0; b < st.rms_cells.size(); ++b) {
    if (st.rms_cells[b] > mg.rigid * st.size_cells[b] + rounding)
      out.push_back({"rigid bodies keep their shape", sim.step, -1,
                     "body " + std::to_string(b) + " is " + fmt(st.rms_cells[b]) +
                         " cells (RMS) off its best rigid motion, more than " +
                         fmt(100 * mg.rigid) + " % of its size (" + fmt(st.size_cells[b]) +
                         " cells)"});
    if (st.fluid_inside[b] > 0)
      out.push_back({"no fluid inside a rigid body", sim.step, -1,
                     std::to_string(st.fluid_inside[b]) + " fluid particles inside body " +
                         std::to_string(b)});
  }
}

}  // namespace

std::string Violation::message() const {
  return "invariant '" + invariant + "' broken at step " + std::to_string(step) +
         (rank >= 0 ? " on rank " + std::to_string(rank) : " (all ranks)") + ": " + detail;
}

double mechanical_energy(Simulation& sim) {
  HostParticles hp = to_host(sim.particles);
  Potential pot(sim.scene);
  double e = 0;
  for (size_t p = 0; p < hp.x.size(); ++p) {
    const Material& m = sim.scene.materials[hp.material[p]];
    double mass = particle_mass(sim.scene, hp.material[p]);
    const Vec3f& v = hp.v[p];
    e += 0.5 * mass * (double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z);
    e += mass * pot.at(hp.x[p], m.buoyancy);
  }
  return sum_all(sim, e);
}

Baseline take_baseline(Simulation& sim) {
  Baseline b;
  b.count = count_by_material(sim, to_host(sim.particles));
  b.energy = mechanical_energy(sim);
  b.melted = sim.report.melted;
  b.emitted = sim.report.emitted;
  b.removed = sim.report.removed;
  return b;
}

std::vector<Violation> check_invariants(Simulation& sim, const Baseline& base, const Margins& mg) {
  HostParticles hp = to_host(sim.particles);
  std::vector<Violation> mine, all;
  check_particles(sim, hp, mg, mine);
  // The first broken per-particle invariant of the lowest rank that saw it.
  const char* names[] = {"finite", "inside the domain", "out of static obstacles"};
  for (const char* name : names) {
    int local = sim.dec.size, first = 0;
    std::string detail;
    for (const Violation& v : mine)
      if (v.invariant == name) local = sim.dec.rank, detail = v.detail;
    MPI_Allreduce(&local, &first, 1, MPI_INT, MPI_MIN, sim.dec.comm);
    if (first == sim.dec.size) continue;
    int len = int(detail.size());
    MPI_Bcast(&len, 1, MPI_INT, first, sim.dec.comm);
    detail.resize(len);
    MPI_Bcast(&detail[0], len, MPI_CHAR, first, sim.dec.comm);
    all.push_back({name, sim.step, first, detail});
  }
  // Particles are made only by sources and lost only to drains (their counts
  // logged); a material changes only by melting, or by flowing in or out.
  std::vector<long long> now = count_by_material(sim, hp);
  const Scene& sc = sim.scene;
  long long flowed = (sim.report.emitted - base.emitted) - (sim.report.removed - base.removed);
  long long melted = sim.report.melted - base.melted, lost = 0;
  std::string where;
  for (size_t m = 0; m < now.size(); ++m) {
    const Material& mat = sim.scene.materials[m];
    long long change = now[m] - base.count[m];
    if (mat.melts) lost -= change;
    bool target = false;
    for (const Material& o : sim.scene.materials)
      target = target || (o.melts && o.melts_into == int(m));
    for (const SourceSpec& src : sc.sources) target = target || src.material == int(m);
    target = target || (sc.drains() && !mat.matched() && !mat.air);
    if (!mat.melts && !target && change != 0)
      where +=
          " " + mat.name + " " + std::to_string(base.count[m]) + " -> " + std::to_string(now[m]);
  }
  long long total0 = 0, total = 0;
  for (size_t m = 0; m < now.size(); ++m) total0 += base.count[m], total += now[m];
  if (total != total0 + flowed || lost != melted || !where.empty())
    all.push_back({"particles and mass kept", sim.step, -1,
                   "particles " + std::to_string(total0) + " -> " + std::to_string(total) +
                       (flowed ? " (in less out " + std::to_string(flowed) + ")" : "") +
                       ", melted " + std::to_string(melted) +
                       " (by material: " + std::to_string(lost) + ")" + where});
  double e = mechanical_energy(sim);
  if (sc.sources.empty() && !sc.obstacles_move() && e > base.energy * (1.0 + mg.energy))
    all.push_back({"energy bounded by the work of the forces", sim.step, -1,
                   "mechanical energy " + fmt(e) + " J, start " + fmt(base.energy) + " J (margin " +
                       fmt(100 * mg.energy) + " %)"});
  check_rigid(sim, mg, all);
  return all;
}

}  // namespace floe
