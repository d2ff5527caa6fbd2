// Point functions that read the grid at a place for output: probes every step
// (probes.csv) and the cell-centred fields of frames (output.fields).
#pragma once
#include "backend/exec.hpp"
#include "model/grid.hpp"

namespace floe {

/// \brief What a sample reads; temperature may be null (no heat in the scene).
struct SampleFields {
  const double* pressure;  // scaled: P = p dt / (rho_ref h)
  const double* u[3];      // face velocities
  const double* fraction;
  const double* temperature;
  double to_pa;  // rho_ref h / dt: P back to pascals
};

constexpr int kSampleValues = 6;  // pressure, u, v, w, fraction, temperature

/// \brief The quantities at the point that lies at `at` (0..1 per axis) inside
/// cell (i, j, k): pressure [Pa], fraction and temperature of the cell, and each
/// velocity component linear between the cell's two faces on its axis (exact
/// for a uniform flow; the faces are where the MAC grid holds that component).
FLOE_HD inline void sample_cell(const GridView& v, const SampleFields& f, int i, int j, int k,
                                const double at[3], double out[kSampleValues]) {
  Index l = v.idx(i, j, k);
  out[0] = f.pressure[l] * f.to_pa;
  for (int a = 0; a < 3; ++a)
    out[1 + a] = (1 - at[a]) * f.u[a][l] + at[a] * f.u[a][l + v.stride(a)];
  out[4] = f.fraction[l];
  out[5] = f.temperature ? f.temperature[l] : 0.0;
}

/// \brief The cell of global position x [m] along axis a, kept on the grid.
FLOE_HD inline int cell_of(const GridView& v, int a, double x, double& at) {
  double s = x / v.h;
  int c = int(s);
  c = c < 0 ? 0 : (c >= v.n[a] ? v.n[a] - 1 : c);
  at = s - c;
  at = at < 0 ? 0 : (at > 1 ? 1 : at);
  return c;
}

}  // namespace floe
