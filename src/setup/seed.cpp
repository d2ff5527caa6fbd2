// Particle seeding on the lattice of seed_lattice.hpp: each point goes to the
// first bubble, body or fluid block that holds it, unless an obstacle (a box
// or a closed mesh) does.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "setup/seed_lattice.hpp"
#include "setup/make_simulation.hpp"
#include "state/make_grid.hpp"
#include "state/simulation.hpp"
#include "kernels/obstacles_k.hpp"
#include "kernels/transfer_k.hpp"

namespace floe {

namespace {
/// A block's velocity at p: its own plus its spin about the shape's centre, v + w x (p - c).
template <class Block>
Vec3 block_velocity(const Block& b, const double p[3]) {
  Vec3 c = b.shape.middle(), v = b.velocity;
  double d[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
  const Vec3& w = b.spin;
  v[0] += w[1] * d[2] - w[2] * d[1];
  v[1] += w[2] * d[0] - w[0] * d[2];
  v[2] += w[0] * d[1] - w[1] * d[0];
  return v;
}
}  // namespace

void seed_particles(Simulation& sim) {
  const Scene& s = sim.scene;
  const Decomposition& d = sim.dec;
  int k = seeds_per_axis(s);
  ObstacleList obs = obstacle_list(s);
  // The static meshes: no particle starts inside one.
  std::vector<double> phi = sim.grid.collider.to_host();
  ColliderField col{phi.empty() ? nullptr : phi.data(), sim.grid.view};
  HostParticles hp;
  hp.columns = sim.particles.columns;
  for (int ck = d.lo[2]; ck < d.hi[2]; ++ck)
    for (int cj = d.lo[1]; cj < d.hi[1]; ++cj)
      for (int ci = d.lo[0]; ci < d.hi[0]; ++ci) {
        std::int64_t cell = (std::int64_t(ck) * s.cells[1] + cj) * s.cells[0] + ci;
        for (int q = 0; q < k * k * k; ++q) {
          std::int64_t id = cell * s.flip.particles_per_cell + q;
          double p[3];
          seed_position(s, {ci, cj, ck}, q, k, p);
          bool blocked = false;
          for (int o = 0; o < obs.n; ++o) blocked = blocked || obs.inside(o, p);
          double grad[3];
          if (blocked || (col.phi && col.at(p, grad) < 0)) continue;
          // Air bubbles come first, then bodies, then the first fluid block that
          // holds the point; with an air phase, air fills the rest.
          auto add = [&](const Vec3& vel, int material, int body, double temperature,
                         const Vec3& spin) {
            hp.x.push_back({float(p[0]), float(p[1]), float(p[2])});
            hp.v.push_back({float(vel[0]), float(vel[1]), float(vel[2])});
            hp.material.push_back(material);
            hp.id.push_back(id);
            hp.body.push_back(body);
            if (hp.columns.shaped) {
              hp.rest.push_back({0, 0, 0});
              hp.x0.push_back(hp.x.back());
            }
            if (hp.columns.thermal) hp.temperature.push_back(float(temperature));
            // APIC: the block's motion v + w x (x - c) has the gradient [w]x.
            if (hp.columns.affine) {
              Vec3f c[3];
              spin_affine(spin[0], spin[1], spin[2], c);
              for (int a = 0; a < 3; ++a) hp.c[a].push_back(c[a]);
            }
          };
          bool placed = false;
          for (size_t b = 0; b < s.bubbles.size() && !placed; ++b)
            if (s.bubbles[b].contains({p[0], p[1], p[2]})) {
              add({0, 0, 0}, s.air, -1, 0.0, {0, 0, 0});
              placed = true;
            }
          for (size_t b = 0; b < s.bodies.size() && !placed; ++b)
            if (s.bodies[b].shape.contains({p[0], p[1], p[2]})) {
              // A solid's particles start inside the walls shrunk by lambda h
              // (Eq. 17), where contact keeps them: a body placed against a
              // wall stays there. (Less than a cell: the particle keeps its cell.)
              const Material& m = s.materials[s.bodies[b].material];
              for (int a = 0; a < 3 && m.solid; ++a)
                p[a] = std::min(std::max(p[a], m.shrink * s.h), s.size[a] - m.shrink * s.h);
              add(block_velocity(s.bodies[b], p), s.bodies[b].material, int(b),
                  s.bodies[b].temperature, s.bodies[b].spin);
              placed = true;
            }
          for (size_t b = 0; b < s.fluids.size() && !placed; ++b)
            if (s.fluids[b].shape.contains({p[0], p[1], p[2]})) {
              add(block_velocity(s.fluids[b], p), s.fluids[b].material, -1,
                  s.fluids[b].temperature, s.fluids[b].spin);
              placed = true;
            }
          // MultiFLIP: air fills whatever is left, at rest.
          if (!placed && s.air >= 0) add({0, 0, 0}, s.air, -1, 0.0, {0, 0, 0});
        }
      }
  sim.particles.resize(0);
  append_particles(sim.particles, hp);
}

void follow_seeded_velocities(Simulation& sim) {
  const Scene& s = sim.scene;
  bool spins = false;
  for (const FluidBlock& f : s.fluids) spins = spins || f.spin[0] || f.spin[1] || f.spin[2];
  if (!spins) return;  // each block's velocity is the same everywhere in it
  std::vector<Vec3f> x = sim.particles.x.to_host(), v = sim.particles.v.to_host();
  std::vector<int> body = sim.particles.body.to_host(), material = sim.particles.material.to_host();
  std::vector<std::int64_t> id = sim.particles.id.to_host();
  int k = seeds_per_axis(s), ppc = s.flip.particles_per_cell;
  for (size_t p = 0; p < x.size(); ++p) {
    if (body[p] >= 0 || material[p] == s.air) continue;
    // The block is the one that held the particle's lattice point (its id
    // says which), wherever the settling took it.
    std::int64_t cell = id[p] / ppc;
    std::array<int, 3> c = s.cell_at(cell);
    double seed[3], now[3] = {x[p].x, x[p].y, x[p].z};
    seed_position(s, {c[0], c[1], c[2]}, int(id[p] % ppc), k, seed);
    for (const FluidBlock& f : s.fluids)
      if (f.shape.contains({seed[0], seed[1], seed[2]})) {
        Vec3 u = block_velocity(f, now);
        v[p] = Vec3f{float(u[0]), float(u[1]), float(u[2])};
        break;
      }
  }
  sim.particles.v.from_host(v);
}

}  // namespace floe
