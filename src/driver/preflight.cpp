// Before any rank allocates: whether the busiest rank's box fits the grid's index
// (under 2^32 cells with its ghost layers) and its memory fits the machine's. The
// estimate is per rank of the even cuts (balance.start then evens the particles
// further): the cells of its box with ghosts at kBytesPerCell and the particles the
// scene's shapes can seed there (their bounding boxes, an upper bound; the whole box
// with an air phase) at kBytesPerParticle, both from the run summary's memory peak on the 64^3 dam break
// (runs/bench/NOTES.md).
#include "driver/preflight.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "decomposition/decomposition.hpp"
#include "backend/array.hpp"
#include "model/grid.hpp"
#include "setup/seed_lattice.hpp"

namespace floe {

namespace {

/// Bytes of the host's memory that can be had now (MemAvailable), 0 if unknown.
double host_available() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0;
  while (in >> key) {
    if (key == "MemAvailable:") {
      in >> kib;
      return kib * 1024;
    }
    in.ignore(1 << 10, '\n');
  }
  return double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
}

/// Particles the scene can seed in the box of cells [lo, hi): an upper bound.
double particles_in(const Scene& s, const Int3& lo, const Int3& hi) {
  double cells = 0;
  auto add = [&](const Shape& sh) {
    Vec3 a0, a1;
    double n = 1;
    shape_bounds(sh, a0, a1);
    for (int a = 0; a < 3; ++a)
      n *= std::max(0.0, std::min(a1[a], hi[a] * s.h) - std::max(a0[a], lo[a] * s.h)) / s.h;
    cells += n;
  };
  double box = double(hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
  if (s.air >= 0) return box * s.flip.particles_per_cell;  // air fills what is left
  for (const FluidBlock& f : s.fluids) add(f.shape);
  for (const BodySpec& b : s.bodies) add(b.shape);
  return std::min(cells, box) * s.flip.particles_per_cell;
}

std::string gib(double bytes) {
  char t[32];
  std::snprintf(t, sizeof t, "%.1f GiB", bytes / (1u << 30));
  return t;
}

}  // namespace

RankNeeds busiest_rank(const Scene& scene, int ranks) {
  Int3 dims = rank_grid(scene.cells, ranks, scene.ranks, kGhost + 1);
  RankNeeds worst;
  Cuts even = even_cuts(scene.cells, dims);
  std::array<std::vector<int>, 3> starts;  // where each rank's box begins, then the end
  for (int a = 0; a < 3; ++a) {
    starts[a].push_back(0);
    for (int count : even[a]) starts[a].push_back(starts[a].back() + count);
  }
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        Int3 lo{starts[0][i], starts[1][j], starts[2][k]},
            hi{starts[0][i + 1], starts[1][j + 1], starts[2][k + 1]};
        RankNeeds n;
        n.cells = 1;
        for (int a = 0; a < 3; ++a) n.cells *= double(hi[a] - lo[a] + 2 * kGhost + 1);
        n.particles = particles_in(scene, lo, hi);
        n.bytes = kBytesPerCell * n.cells + kBytesPerParticle * n.particles;
        if (n.bytes > worst.bytes) worst = n;
      }
  return worst;
}

void check_fits(const Scene& scene, int ranks, const Exec& ex, MPI_Comm comm) {
  RankNeeds need = busiest_rank(scene, ranks);
  auto fail = [&](const std::string& why) {
    throw SceneError(scene.file, scene.domain_line, "domain", why);
  };
  if (need.cells >= double(Index(1) << 32)) {
    std::ostringstream m;
    m << "a rank's box of " << need.cells << " cells (ghost layers included) is over 2^32, "
      << "the most one rank indexes: use more ranks or a coarser cell_size";
    fail(m.str());
  }
  // The memory each rank on this node can have: the node's (or its GPU's) over the
  // ranks that share it; the tightest node decides.
  MPI_Comm node;
  MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int local = 1;
  MPI_Comm_size(node, &local);
  MPI_Comm_free(&node);
  double have = 0;
  if (ex.on_device()) {
    int gpus = std::max(1, memory::device_count());
    have = memory::device_free_bytes() / std::max(1, (local + gpus - 1) / gpus);
  } else {
    have = host_available() / local;
  }
  MPI_Allreduce(MPI_IN_PLACE, &have, 1, MPI_DOUBLE, MPI_MIN, comm);
  if (have > 0 && need.bytes > have) {
    std::ostringstream m;
    m.precision(3);
    m << "the busiest rank needs about " << gib(need.bytes) << " (" << need.cells
      << " cells of its box with ghost layers, up to " << need.particles << " particles) but has "
      << gib(have) << " of " << (ex.on_device() ? "device" : "host") << " memory (" << local
      << " rank(s) on its node share it): use more ranks or nodes, or a coarser cell_size";
    fail(m.str());
  }
}

}  // namespace floe
