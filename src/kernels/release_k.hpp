// Point functions of Alg. 2 (Sec. 6): releasing a particle of an immiscible
// liquid that strays from its body.
#pragma once
#include <cstdint>

#include "backend/exec.hpp"
#include "kernels/hash_k.hpp"
#include "kernels/vec_k.hpp"

namespace floe {

/// \brief What the release kernel reads of one body this step.
struct ReleaseRow {
  bool on = false;            // an immiscible body with more than one member
  double c = 0;               // the material's release distance, in mean distances
  bool conservative = false;  // leave a released particle where it is
  Vec3d com;                  // x_cm
  double mean_distance = 0;   // mean |x_i - x_cs| over the body (x_cs its geometric centre)
};

/// \brief Alg. 2's test: the particle at x is farther from x_cm than c mean distances.
FLOE_HD inline bool strays(const ReleaseRow& t, const Vec3d& x) {
  Vec3d d = x - t.com;
  return t.on && sqrt(dot(d, d)) > t.c * t.mean_distance;
}

/// \brief Alg. 2's new position of a released particle: x_cm + random(dx), each
/// axis within half a cell h of x_cm, from a hash of the particle's id and the
/// step (the same on any rank count).
FLOE_HD inline Vec3d released_position(const ReleaseRow& t, std::int64_t id, std::uint64_t step,
                                       double h) {
  Vec3d q;
  for (int a = 0; a < 3; ++a) {
    std::uint64_t key = (std::uint64_t(id) * 3 + a) ^ (step << 44);
    q[a] = t.com[a] + (unit_random(key) - 0.5) * h;
  }
  return q;
}

}  // namespace floe
