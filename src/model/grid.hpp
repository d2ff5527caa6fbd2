// The MAC grid of one rank: its owned box of cells plus kGhost layers, all
// fields on one index space. Face a of cell (i,j,k) is the face at the low side
// of that cell along axis a (u_i sits at x = i h, y = (j+1/2) h, z = (k+1/2) h);
// the extent has one more layer on the high side so the last face exists.
#pragma once
#include <array>
#include <vector>

#include "backend/array.hpp"
#include "backend/exec.hpp"

namespace floe {

constexpr int kGhost = 3;

enum CellKind : int { kAir = 0, kLiquid = 1, kSolid = 2 };

/// \brief Index arithmetic of a rank's grid, passed to kernels by value.
struct GridView {
  int lo[3], hi[3];  // owned cells [lo, hi), global indices
  int n[3];          // global cells
  int ex[3];         // local extent: hi - lo + 2 kGhost + 1
  double h;

  FLOE_HD Index idx(int i, int j, int k) const {
    return (Index(k - lo[2] + kGhost) * ex[1] + (j - lo[1] + kGhost)) * ex[0] +
           (i - lo[0] + kGhost);
  }
  FLOE_HD Index count() const { return Index(ex[0]) * ex[1] * ex[2]; }
  /// Global (i,j,k) of local linear index l. In 32-bit arithmetic, several
  /// times faster than 64-bit division on the CPU (view_of keeps a rank's
  /// extent under 2^32 cells).
  FLOE_HD void ijk(Index l, int& i, int& j, int& k) const {
    unsigned u = unsigned(l), x = unsigned(ex[0]), y = unsigned(ex[1]);
    unsigned row = u / x;
    i = int(u - row * x) + lo[0] - kGhost;
    j = int(row % y) + lo[1] - kGhost;
    k = int(row / y) + lo[2] - kGhost;
  }
  /// Linear stride along axis a.
  FLOE_HD Index stride(int a) const { return a == 0 ? 1 : (a == 1 ? ex[0] : Index(ex[0]) * ex[1]); }
  /// Local coordinate (0 at the first ghost layer) of global index c along axis a.
  FLOE_HD int local(int a, int c) const { return c - lo[a] + kGhost; }
  FLOE_HD bool owned(int i, int j, int k) const {
    return i >= lo[0] && i < hi[0] && j >= lo[1] && j < hi[1] && k >= lo[2] && k < hi[2];
  }
  /// True unless (i,j,k) is on the outermost layer of the extent (whose low neighbour is missing).
  FLOE_HD bool interior(int i, int j, int k) const {
    return local(0, i) > 0 && local(1, j) > 0 && local(2, k) > 0 && local(0, i) < ex[0] - 1 &&
           local(1, j) < ex[1] - 1 && local(2, k) < ex[2] - 1;
  }
  Index owned_count() const { return Index(hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]); }
};

/// \brief Where a moving mesh obstacle's rest-frame distance lies in
/// MacGrid::rest_phi: from `offset`, n[0] x n[1] x n[2] points (x fastest) at
/// origin + (i, j, k) h.
struct RestField {
  Index offset;
  double origin[3];
  int n[3];
  int collider;  // its index among the scene's mesh obstacles
};

/// \brief The fields of the MAC grid on this rank (device resident on cuda).
struct MacGrid {
  GridView view;
  std::array<Array<double>, 3> u;       // face velocities
  std::array<Array<double>, 3> u_old;   // face velocities after p2g (FLIP delta base)
  std::array<Array<double>, 3> weight;  // p2g mass weights; then scratch: weight[0] holds the
                                        // pressure rows' diagonal from assemble_cells to the solve,
                                        // or all three the particles' shift inside project_density
  std::array<Array<double>, 3> coef;    // rho_ref / rho at the face (variable-density solve)
  std::array<Array<int>, 3> valid;      // face has a value (for extrapolation)
  Array<double> fraction;               // liquid volume fraction at cells (level set)
  Array<double> pressure;               // P = p dt / (rho h), scaled pressure
  Array<double> rhs;                    // -h div u on liquid cells
  Array<double> potential;              // the density solve's Q (only with density_projection)
  Array<int> cell;                      // CellKind
  Array<int> solid;                     // non-zero where solid: 1 walls and boxes, 2 a mesh's cells
  Array<double> fill;                   // fraction a full cell's particles reach here past walls
  Array<double> collider;  // signed distance to the mesh obstacles at cell centres, m (with them)
  Array<double> corner;    // the same at the cells' corners (CornerView's nodes): the faces' shares
  Array<int> mover;        // which mesh obstacle is nearest a cell (where obstacles move)
  std::array<Array<double>, 3> wall_u;  // a moving obstacle's velocity on its boundary and cut faces
  // With mesh obstacles: each face's open share (1 but where a mesh cuts a face
  // between two open cells, open_share from its corners), and the solve's
  // coefficients, coef times it (cut_coef).
  std::array<Array<double>, 3> open, open_coef;
  // With still meshes: 1 on a face whose centre-to-centre line crosses one
  // twice (a part thinner than a cell across it: crossed_twice), which shuts it;
  // empty on an axis where none is.
  std::array<Array<char>, 3> thin;
  // Each cell's kind and shut low faces in a byte, for the host's search of
  // sealed liquid (balance_sealed_regions); made at its first use.
  Array<char> seal_marks;
  long long seal_searched = -1000000;  // the step of the last search
  bool sealed = false;                 // whether it found a sealed region
  // Where obstacles move: the still meshes' distance and nearest (collider and
  // mover start from them each step), and each moving mesh's distance in its
  // own rest frame on a lattice of spacing h around it, sampled through the
  // inverse of its pose each step.
  Array<double> still_phi, still_corner, rest_phi;
  Array<int> still_mover;
  std::vector<RestField> rest_field;
  Array<int> body;  // with bodies: 1 in cells holding a body's particle (project_pressure)
  Array<double> temperature;            // cell temperature after the heat step (empty without heat)
  // The air phase of MultiFLIP (empty without air): its own face velocities,
  // their FLIP base and valid marks, the face coefficient of the combined
  // two-phase solve (the air weights during p2g), and the velocity that solve
  // sees on each face (that of the phase the face lies in).
  std::array<Array<double>, 3> ua, ua_old, mix, seen;
  std::array<Array<int>, 3> valid_a;
  bool has_air() const { return ua[0].size() > 0; }
};

}  // namespace floe
