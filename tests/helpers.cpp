#include "helpers.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <omp.h>

#include "io/checkpoint.hpp"
#include "setup/make_simulation.hpp"
#include "setup/scene_file.hpp"
#include "stages/stages.hpp"

namespace floe::test {

bool backend_missing() {
  const char* b = std::getenv("FLOE_TEST_BACKEND");
  return b && std::string(b) == "cuda" && !cuda_available();
}

Exec backend() {
  const char* b = std::getenv("FLOE_TEST_BACKEND");
  if (!b || std::string(b) != "cuda" || !cuda_available()) return Exec{};
  return make_exec("cuda", world_rank());
}

std::string source_dir() {
  const char* d = std::getenv("FLOE_SOURCE_DIR");
  return d ? d : FLOE_SOURCE_DIR;
}

int world_rank() {
  int r;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int world_size() {
  int s;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

std::string shared_dir(const std::string& name) {
  long long pid = getpid();
  MPI_Bcast(&pid, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  namespace fs = std::filesystem;
  std::string d =
      (fs::temp_directory_path() / ("floe_" + name + "_" + std::to_string(pid))).string();
  // Every rank done with what the last call gave it (a rank may still be
  // reading a mesh written there) before rank 0 clears it.
  MPI_Barrier(MPI_COMM_WORLD);
  if (world_rank() == 0) fs::remove_all(d);
  MPI_Barrier(MPI_COMM_WORLD);
  return d;
}

std::string box_obj(const std::string& name, const double x[2], const double y[2],
                    const double z[2]) {
  std::string dir = shared_dir(name), obj = dir + "/box.obj";
  if (world_rank() == 0) {
    std::filesystem::create_directories(dir);
    std::ofstream f(obj);
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) f << "v " << x[i] << ' ' << y[j] << ' ' << z[k] << '\n';
    // The six faces (vertex i + 2 j + 4 k + 1), outward.
    f << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return obj;
}

RunOptions quiet_to(const std::string& dir) {
  RunOptions opt;
  opt.out = dir;
  opt.quiet = true;
  return opt;
}

RunOptions unwritten(Index max_steps) {
  RunOptions opt;
  opt.write = false;
  opt.quiet = true;
  opt.max_steps = max_steps;
  return opt;
}

Scene scene_from(const std::string& yaml, const std::vector<std::string>& sets) {
  return parse_scene(yaml, "test.yaml", sets);
}

std::string free_block_yaml(double vx, double vy, double vz) {
  std::ostringstream s;
  s << "domain: {size: [1, 1, 1], cell_size: 0.0625}\n"
    << "gravity: [0, 0, 0]\n"
    << "materials: {water: {density: 1000}}\n"
    << "fluids: [{shape: box, material: water, min: [0.25, 0.25, 0.25], max: [0.75, 0.75, 0.75],\n"
    << "          velocity: [" << vx << ", " << vy << ", " << vz << "]}]\n"
    << "time: {frames: 1, fps: 30}\n";
  return s.str();
}

std::string dam_break_yaml(int nx, int ny, int nz) {
  std::ostringstream s;
  s.precision(17);
  double h = 1.0 / nx;
  s << "domain: {size: [1.0, " << ny * h << ", " << nz * h << "], cell_size: " << h << "}\n"
    << "materials: {water: {density: 1000}}\n"
    << "fluids:\n  - {shape: box, material: water, min: [0, 0, 0], max: [0.4, " << 0.75 * ny * h
    << ", " << nz * h << "]}\n"
    << "time: {frames: 10, fps: 25, cfl: 1.0}\n"
    << "flip: {ratio: 0.95, particles_per_cell: 8, seed: 3}\n"
    << "pressure: {rtol: 1.0e-8}\n";
  return s.str();
}

Stepped::Stepped(const Scene& s)
    : sim(make_simulation(s, MPI_COMM_WORLD, backend())), stages(build_pipeline(s, sim.dec.size)) {}

Stepped::Stepped(Simulation&& from)
    : sim(std::move(from)), stages(build_pipeline(sim.scene, sim.dec.size)) {}

void Stepped::step(double dt) { run_substep(sim, stages, dt, clock); }

double Stepped::step_cfl(double until) {
  double dt = choose_dt(sim, until);
  step(dt);
  return dt;
}

void project_swirl(Simulation& sim, double dt) {
  HostParticles hp = to_host(sim.particles);
  for (size_t p = 0; p < hp.x.size(); ++p) {
    float x = hp.x[p].x, y = hp.x[p].y, z = hp.x[p].z;
    hp.v[p] = {std::sin(6 * y) - x, std::cos(5 * z) + 0.5f * y, std::sin(4 * x) * z};
  }
  sim.particles.v.from_host(hp.v);
  p2g(sim, dt);
  if (sim.grid.has_air()) p2g_air(sim, dt);
  apply_forces(sim, dt);
  build_level_set(sim, dt);
  project_pressure(sim, dt);
}

Positions collect(Simulation& sim) {
  HostParticles hp = to_host(sim.particles);
  int n = int(hp.size()), size = sim.dec.size;
  std::vector<int> counts(size), offsets(size, 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, sim.dec.comm);
  for (int r = 1; r < size; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  int total = offsets[size - 1] + counts[size - 1];
  std::vector<long long> ids(sim.dec.rank == 0 ? total : 0);
  std::vector<float> xs(sim.dec.rank == 0 ? 3 * total : 0);
  std::vector<long long> my_ids(hp.id.begin(), hp.id.end());
  MPI_Gatherv(my_ids.data(), n, MPI_LONG_LONG, ids.data(), counts.data(), offsets.data(),
              MPI_LONG_LONG, 0, sim.dec.comm);
  for (int r = 0; r < size; ++r) counts[r] *= 3, offsets[r] *= 3;
  MPI_Gatherv(hp.x.data(), 3 * n, MPI_FLOAT, xs.data(), counts.data(), offsets.data(), MPI_FLOAT, 0,
              sim.dec.comm);
  Positions out;
  for (size_t i = 0; i < ids.size(); ++i) out[ids[i]] = {xs[3 * i], xs[3 * i + 1], xs[3 * i + 2]};
  return out;
}

double max_separation(const Positions& a, const Positions& b, double h) {
  if (a.size() != b.size()) return -1;
  double worst = 0;
  for (const auto& [id, p] : a) {
    auto it = b.find(id);
    if (it == b.end()) return -1;
    const Vec3f& q = it->second;
    double d = std::sqrt((p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y) +
                         (p.z - q.z) * (p.z - q.z));
    worst = std::max(worst, d / h);
  }
  return worst;
}

Restarted run_and_restart(const Scene& s, const std::string& dir) {
  int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  Restarted r{make_simulation(s, MPI_COMM_WORLD, backend()), make_simulation(s, MPI_COMM_WORLD, backend())};
  run(r.whole, quiet_to(dir + "/a"));
  std::string oldest;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/a/checkpoints"))
    oldest = oldest.empty() ? e.path().string() : std::min(oldest, e.path().string());
  read_checkpoint(r.resumed, oldest);
  r.from_frame = r.resumed.frame;
  RunOptions opt = quiet_to(dir + "/b");
  opt.resumed = true;
  run(r.resumed, opt);
  omp_set_num_threads(threads);
  return r;
}

}  // namespace floe::test
