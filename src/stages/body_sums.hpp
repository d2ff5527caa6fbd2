// Per-body reductions over all ranks (see src/stages/body_sums.cpp).
#pragma once
#include <cmath>
#include <vector>

#include "state/simulation.hpp"
#include "kernels/body_frame_k.hpp"

namespace floe {

/// \brief The speed below which a body meeting a wall rests on it rather than
/// lands: two steps of gravity (the walls hold it; no bounce, no parting).
inline double resting_speed(const Vec3& g, double dt) {
  return 2 * std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) * dt;
}

/// \brief Rest centre of mass, offsets q, Aqq and Aqq~ of every body, from the
/// particles as they are now; call after seeding and when members change.
void build_body_rest(Simulation& sim);

/// \brief How many particles over all ranks have left[p] set (the members that
/// left their bodies this step, by melting or release).
long long members_left(Simulation& sim, const Array<int>& left);

/// \brief After members left (melting), re-centres the rest offsets on the
/// remaining members' rest centre of mass and rebuilds Aqq, Aqq~ from them;
/// the rest shape of what remains is unchanged. A body left empty is retired
/// (no members, no goals).
void rebuild_body_rest(Simulation& sim);

/// \brief The shape-matching sums of every body (kBodySums doubles each, about
/// body.com), reduced over all ranks.
std::vector<double> body_step_sums(Simulation& sim);

/// Which positions a body's sums take their offsets from: the start of the step
/// (x0, where the particles gave the grid their velocities; before shape
/// matching, when body.com is still the step's start) or now (x, about the
/// body.com that shape matching moved: where a rigid move turns them).
enum class BodyAt { start, now };

/// \brief Mass, momentum, angular momentum and inertia of every body about its
/// com (kMomentumSums doubles each), the offsets from the positions `at` says.
std::vector<double> body_momentum_sums(Simulation& sim, BodyAt at = BodyAt::start);

/// \brief Adds dw_b x (x - com_b) to the velocity of every particle of body b
/// (dw: 3 values a body).
void add_body_spin(Simulation& sim, const std::vector<double>& dw);

/// \brief Angular momentum about its centre of mass (3) and kinetic energy (1)
/// of every body as it is now, reduced over all ranks (for bodies.csv).
constexpr int kMotionSums = 4;
std::vector<double> body_motion(Simulation& sim);

/// \brief The bodies' current centres of mass (the sums' reference points), on
/// the backend.
Array<double> body_centres(const Simulation& sim);

/// \brief The element-wise sum of a backend array over all ranks, on the host.
std::vector<double> sum_over_ranks(const Simulation& sim, const Array<double>& local);

/// Adds f(p, out[K]) of every body particle into acc[body * K + k], then
/// reduces over the ranks. f fills K doubles for its particle.
template <int K, class F>
std::vector<double> sum_over_bodies(Simulation& sim, F f) {
  int nb = int(sim.bodies.size());
  Array<double> acc(sim.exec, Index(nb) * K);
  acc.zero();
  const int* body = sim.particles.body.data();
  sum_by_key<K>(
      sim.exec, sim.particles.size(), nb, FLOE_LAMBDA(Index p) { return body[p]; }, f, acc.data());
  return sum_over_ranks(sim, acc);
}

/// \brief Where every body is now (its rest shape under its last match), on the
/// backend, for the contact kernels.
Array<BodyFrame> body_frames(Simulation& sim);

/// \brief Adds dv[3 b .. 3 b + 2] to the velocity of every particle of body b.
void add_body_velocity(Simulation& sim, const std::vector<double>& dv);

}  // namespace floe
