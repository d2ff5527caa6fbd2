// Per-body sums over the particles each rank holds, reduced over all ranks in
// one MPI_Allreduce: the rest data at creation and the shape-matching sums of
// every step (Eqs. 8, 9, 11), in double, about a reference point near the body.
#include <vector>

#include "backend/for_each.hpp"
#include "model/bodies.hpp"
#include "stages/body_sums.hpp"
#include "decomposition/comm_clock.hpp"
#include "kernels/body_frame_k.hpp"
#include "kernels/materials_k.hpp"
#include "kernels/shape_match_k.hpp"

namespace floe {

namespace {

/// Aqq, Aqq~, sum m q~ and the member count of every body from the offsets q.
void rest_data(Simulation& sim) {
  const MaterialTable mt = sim.materials;
  const ParticleView P = sim.particles.view();
  int nb = int(sim.bodies.size());
  std::vector<double> rs = sum_over_bodies<kRestSums>(
      sim, FLOE_LAMBDA(Index p, double* o) {
        double m = mt.mass[P.material[p]], t[9];
        quadratic_terms(P.rest[p].x, P.rest[p].y, P.rest[p].z, t);
        o[0] = m;
        for (int i = 0; i < 9; ++i) o[1 + i] = m * t[i];
        for (int i = 0; i < 9; ++i)
          for (int j = 0; j < 9; ++j) o[10 + 9 * i + j] = m * t[i] * t[j];
      });
  std::vector<double> counts = sum_over_bodies<1>(
      sim, FLOE_LAMBDA(Index, double* o) { o[0] = 1; });
  for (int b = 0; b < nb; ++b) {
    set_rest(sim.bodies[b], rs.data() + Index(b) * kRestSums);
    sim.bodies[b].members = (long long)(counts[b] + 0.5);
  }
}

/// to[p] = from[p] + sign d_b for every particle p of a body b (d: 3 values a body).
void offset_members(Simulation& sim, Vec3f* to, const Vec3f* from, const std::vector<double>& d,
                    double sign) {
  Array<double> dd(sim.exec, 0);
  dd.from_host(d);
  const double* k = dd.data();
  const ParticleView P = sim.particles.view();
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    int b = P.body[p];
    if (b < 0) return;
    to[p] = Vec3f{float(from[p].x + sign * k[3 * b]), float(from[p].y + sign * k[3 * b + 1]),
                  float(from[p].z + sign * k[3 * b + 2])};
  });
}

}  // namespace

Array<double> body_centres(const Simulation& sim) {
  std::vector<double> ref(3 * sim.bodies.size());
  for (size_t b = 0; b < sim.bodies.size(); ++b)
    for (int a = 0; a < 3; ++a) ref[3 * b + a] = sim.bodies[b].com[a];
  Array<double> r(sim.exec, 0);
  r.from_host(ref);
  return r;
}

std::vector<double> sum_over_ranks(const Simulation& sim, const Array<double>& local) {
  std::vector<double> l = local.to_host(), g(l.size());
  sim.dec.allreduce(l.data(), g.data(), int(l.size()), MPI_SUM);
  return g;
}

void add_body_velocity(Simulation& sim, const std::vector<double>& dv) {
  const ParticleView P = sim.particles.view();
  offset_members(sim, P.v, P.v, dv, 1.0);
}

void build_body_rest(Simulation& sim) {
  int nb = int(sim.bodies.size());
  if (nb == 0) return;
  const MaterialTable mt = sim.materials;
  const ParticleView P = sim.particles.view();
  // Rest centre of mass (Eq. 8), then the offsets q from it.
  std::vector<double> com = sum_over_bodies<4>(
      sim, FLOE_LAMBDA(Index p, double* o) {
        double m = mt.mass[P.material[p]];
        o[0] = m, o[1] = m * P.x[p].x, o[2] = m * P.x[p].y, o[3] = m * P.x[p].z;
      });
  std::vector<double> h(3 * nb);
  for (int b = 0; b < nb; ++b) {
    Body& body = sim.bodies[b];
    body.members = 0;
    for (int a = 0; a < 3; ++a) {
      body.rest_com[a] = com[4 * b] > 0 ? com[4 * b + 1 + a] / com[4 * b] : 0.0;
      body.com[a] = h[3 * b + a] = body.rest_com[a];
    }
  }
  offset_members(sim, P.rest, P.x, h, -1.0);
  rest_data(sim);
  for (Body& b : sim.bodies) b.seeded = b.members;
}

std::vector<double> body_step_sums(Simulation& sim) {
  const MaterialTable mt = sim.materials;
  Array<double> r = body_centres(sim);
  const double* rp = r.data();
  const ParticleView P = sim.particles.view();
  return sum_over_bodies<kBodySums>(
      sim, FLOE_LAMBDA(Index p, double* o) {
        int b = P.body[p];
        double m = mt.mass[P.material[p]], t[9];
        double d[3] = {P.x[p].x - rp[3 * b], P.x[p].y - rp[3 * b + 1], P.x[p].z - rp[3 * b + 2]};
        quadratic_terms(P.rest[p].x, P.rest[p].y, P.rest[p].z, t);
        o[0] = m;
        for (int a = 0; a < 3; ++a) o[1 + a] = m * d[a];
        for (int a = 0; a < 3; ++a)
          for (int i = 0; i < 9; ++i) o[4 + 9 * a + i] = m * d[a] * t[i];  // Eq. 11
      });
}

long long members_left(Simulation& sim, const Array<int>& left) {
  const int* l = left.data();
  double local = FLOE_SUM(sim.exec, sim.particles.size(), p, { return double(l[p]); });
  double total = 0;
  sim.dec.allreduce(&local, &total, 1, MPI_SUM);
  return (long long)total;
}

void rebuild_body_rest(Simulation& sim) {
  int nb = int(sim.bodies.size());
  if (nb == 0) return;
  const MaterialTable mt = sim.materials;
  const ParticleView P = sim.particles.view();
  std::vector<double> s = sum_over_bodies<7>(
      sim, FLOE_LAMBDA(Index p, double* o) {
        double m = mt.mass[P.material[p]];
        o[0] = m, o[1] = m * P.rest[p].x, o[2] = m * P.rest[p].y, o[3] = m * P.rest[p].z;
        o[4] = m * P.x[p].x, o[5] = m * P.x[p].y, o[6] = m * P.x[p].z;
      });
  std::vector<double> shift(3 * nb, 0.0);
  for (int b = 0; b < nb; ++b) {
    Body& body_b = sim.bodies[b];
    double M = s[7 * b];
    for (int a = 0; a < 3; ++a) {
      shift[3 * b + a] = M > 0 ? s[7 * b + 1 + a] / M : 0.0;
      body_b.rest_com[a] += shift[3 * b + a];
      if (M > 0) body_b.com[a] = s[7 * b + 4 + a] / M;
    }
  }
  offset_members(sim, P.rest, P.rest, shift, -1.0);
  rest_data(sim);
}

void add_body_spin(Simulation& sim, const std::vector<double>& dw) {
  Array<double> w(sim.exec, 0), c = body_centres(sim);
  w.from_host(dw);
  const double *k = w.data(), *cp = c.data();
  const ParticleView P = sim.particles.view();
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    int b = P.body[p];
    if (b < 0) return;
    Vec3d r = Vec3d(P.x[p]) - Vec3d(cp[3 * b], cp[3 * b + 1], cp[3 * b + 2]);
    P.v[p] = (Vec3d(P.v[p]) + cross(Vec3d(k[3 * b], k[3 * b + 1], k[3 * b + 2]), r)).to_float();
  });
}

std::vector<double> body_momentum_sums(Simulation& sim, BodyAt at) {
  const MaterialTable mt = sim.materials;
  Array<double> r = body_centres(sim);
  const double* rp = r.data();
  const ParticleView P = sim.particles.view();
  const Vec3f* x = at == BodyAt::now ? P.x : P.x0;
  return sum_over_bodies<kMomentumSums>(
      sim, FLOE_LAMBDA(Index p, double* o) {
        int b = P.body[p];
        double m = mt.mass[P.material[p]];
        double d[3] = {x[p].x - rp[3 * b], x[p].y - rp[3 * b + 1], x[p].z - rp[3 * b + 2]};
        double u[3] = {P.v[p].x, P.v[p].y, P.v[p].z}, rr = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        o[0] = m;
        for (int a = 0; a < 3; ++a) o[1 + a] = m * u[a];
        o[4] = m * (d[1] * u[2] - d[2] * u[1]);
        o[5] = m * (d[2] * u[0] - d[0] * u[2]);
        o[6] = m * (d[0] * u[1] - d[1] * u[0]);
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) o[7 + 3 * i + j] = m * ((i == j ? rr : 0.0) - d[i] * d[j]);
      });
}

std::vector<double> body_motion(Simulation& sim) {
  Array<double> r = body_centres(sim);
  const double* rp = r.data();
  const MaterialTable mt = sim.materials;
  const ParticleView P = sim.particles.view();
  return sum_over_bodies<kMotionSums>(
      sim, FLOE_LAMBDA(Index p, double* o) {
        int b = P.body[p];
        double m = mt.mass[P.material[p]];
        double d[3] = {P.x[p].x - rp[3 * b], P.x[p].y - rp[3 * b + 1], P.x[p].z - rp[3 * b + 2]};
        double u[3] = {P.v[p].x, P.v[p].y, P.v[p].z};
        o[0] = m * (d[1] * u[2] - d[2] * u[1]);
        o[1] = m * (d[2] * u[0] - d[0] * u[2]);
        o[2] = m * (d[0] * u[1] - d[1] * u[0]);
        o[3] = 0.5 * m * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
      });
}

Array<BodyFrame> body_frames(Simulation& sim) {
  std::vector<BodyFrame> f(sim.bodies.size());
  for (size_t b = 0; b < f.size(); ++b) {
    const Body& body = sim.bodies[b];
    BodyFrame& k = f[b];
    // The seeding shape is the body's volume only while it has all its
    // members; a melting body keeps contact (Eqs. 19-20) but no volume. An
    // immiscible liquid has neither.
    bool volume = body.members == body.seeded && !body.immiscible;
    k.kind = volume ? int(body.shape.kind) : 3;
    k.axis = body.shape.axis;
    for (int a = 0; a < 3; ++a) {
      k.lo[a] = body.shape.lo[a], k.hi[a] = body.shape.hi[a], k.center[a] = body.shape.center[a];
      k.c[a] = body.com[a], k.rest_com[a] = body.rest_com[a], k.v[a] = body.velocity[a];
    }
    k.radius = body.shape.radius, k.height = body.shape.height, k.inner = body.shape.inner_radius;
    for (int i = 0; i < 9; ++i) k.R[i] = body.rotation[i];
  }
  Array<BodyFrame> out(sim.exec, 0);
  out.from_host(f);
  return out;
}

}  // namespace floe
