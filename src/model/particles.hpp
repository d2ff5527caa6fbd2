// Particles, structure of arrays, resident where the backend computes.
#pragma once
#include <cstdint>
#include <vector>

#include "backend/array.hpp"

namespace floe {

/// \brief Which optional columns particles carry: only what the scene's
/// stages read (a plain liquid carries neither).
struct ParticleColumns {
  bool thermal = false;  // the scene has heat: a temperature (Sec. 5.3)
  bool shaped = false;   // the scene has bodies: rest offsets q and start-of-step positions x0
  bool affine = false;   // flip.transfer apic: the velocity's gradient, a row per component
};

/// \brief The columns of a ParticleSet as pointers, for kernels (a lambda
/// takes it by value); the optional columns are null where absent.
struct ParticleView {
  Vec3f* x;
  Vec3f* v;
  int* material;
  std::int64_t* id;
  int* body;
  Vec3f* rest;
  Vec3f* x0;
  float* temperature;
  Vec3f* c[3];  // c[a] = grad u_a at the particle (apic), null otherwise
};

/// \brief The FLIP particles this rank owns.
struct ParticleSet {
  Array<Vec3f> x;            // position
  Array<Vec3f> v;            // velocity
  Array<int> material;       // index into Scene::materials
  Array<std::int64_t> id;    // global, rank-independent identity
  Array<int> body;           // index into Simulation::bodies, -1 for free fluid
  Array<Vec3f> rest;         // q: offset from the body's rest centre of mass (Eq. 9); when shaped
  Array<Vec3f> x0;           // position at the start of the step (Eq. 12); when shaped
  Array<float> temperature;  // Sec. 5.3; when thermal
  Array<Vec3f> c[3];         // APIC's affine part: c[a] = grad u_a (1/s); when affine
  ParticleColumns columns;

  Index size() const { return x.size(); }
  ParticleView view() {
    return {x.data(),  v.data(),           material.data(),
            id.data(), body.data(),        rest.data(),
            x0.data(), temperature.data(), {c[0].data(), c[1].data(), c[2].data()}};
  }
  void bind(const Exec& ex);
  void resize(Index n);
};

/// \brief Host copy of particles, for seeding, migration staging and I/O.
struct HostParticles {
  std::vector<Vec3f> x, v;
  std::vector<int> material;
  std::vector<std::int64_t> id;
  std::vector<int> body;
  std::vector<Vec3f> rest, x0;
  std::vector<float> temperature;
  std::vector<Vec3f> c[3];
  ParticleColumns columns;
  Index size() const { return Index(x.size()); }
};

/// \brief Calls f(column) for every per-particle column of a particle store
/// (device or host), in a fixed order: the one place that lists the columns.
template <class P, class F>
void for_each_column(P& p, F&& f) {
  f(p.x);
  f(p.v);
  f(p.material);
  f(p.id);
  f(p.body);
  if (p.columns.shaped) {
    f(p.rest);
    f(p.x0);
  }
  if (p.columns.thermal) f(p.temperature);
  if (p.columns.affine) f(p.c[0]), f(p.c[1]), f(p.c[2]);
}

/// \brief Calls f(a_column, b_column) for each pair of matching columns of two
/// particle stores (device or host), in the fixed column order.
template <class A, class B, class F>
void zip_columns(A& a, B& b, F&& f) {
  f(a.x, b.x);
  f(a.v, b.v);
  f(a.material, b.material);
  f(a.id, b.id);
  f(a.body, b.body);
  if (a.columns.shaped && b.columns.shaped) {
    f(a.rest, b.rest);
    f(a.x0, b.x0);
  }
  if (a.columns.thermal && b.columns.thermal) f(a.temperature, b.temperature);
  if (a.columns.affine && b.columns.affine)
    for (int k = 0; k < 3; ++k) f(a.c[k], b.c[k]);
}

/// \brief Keeps the particles listed in `keep` (a device/host index array of the
/// particles' backend), in that order, dropping the rest.
void select_particles(const Exec& ex, ParticleSet& p, const Array<Index>& keep);

/// \brief Removes the particles listed in `gone` (ascending) by moving the last
/// survivors into their places: a few moves per removed particle instead of a
/// copy of every column; the order of the others changes.
void remove_particles(const Exec& ex, ParticleSet& p, const std::vector<Index>& gone);
/// \brief Copies the particles listed in `which` to the host.
HostParticles gather_particles(const Exec& ex, ParticleSet& p, const Array<Index>& which);
/// \brief Appends host particles at the end.
void append_particles(ParticleSet& p, HostParticles& h);
/// \brief Copies all particles to the host.
HostParticles to_host(ParticleSet& p);

}  // namespace floe
