#include "io/checkpoint.hpp"

#include <algorithm>
#include <filesystem>
#include <numeric>

#include "setup/rebalance.hpp"
#include "solvers/pressure_solver.hpp"
#include "io/hdf5_io.hpp"
#include "io/provenance.hpp"
#include "stages/stages.hpp"

namespace floe {

namespace fs = std::filesystem;

namespace {

const char* kFormat = "floe checkpoint";
/// 2: every dataset carries a checksum (h5::Checksums) that a restart verifies;
/// version 1 files, without them, are still read.
constexpr int kFormatVersion = 2;
constexpr int kOldestVersion = 1;
/// Doubles per body: members, seeded, mass, rest_com, com, aqq_inv, aqq9_inv,
/// sum_mq9, rotation, velocity.
constexpr int kBodyState = 3 + 3 + 3 + 9 + 81 + 9 + 9 + 3;

std::vector<double> pack_bodies(const std::vector<Body>& bodies) {
  std::vector<double> out;
  for (const Body& b : bodies) {
    out.push_back(double(b.members));
    out.push_back(double(b.seeded));
    out.push_back(b.mass);
    for (const double* f : {b.rest_com, b.com}) out.insert(out.end(), f, f + 3);
    out.insert(out.end(), b.aqq_inv, b.aqq_inv + 9);
    out.insert(out.end(), b.aqq9_inv, b.aqq9_inv + 81);
    out.insert(out.end(), b.sum_mq9, b.sum_mq9 + 9);
    out.insert(out.end(), b.rotation, b.rotation + 9);
    out.insert(out.end(), b.velocity, b.velocity + 3);
  }
  return out;
}

void unpack_bodies(const std::vector<double>& in, std::vector<Body>& bodies) {
  const double* s = in.data();
  for (Body& b : bodies) {
    b.members = (long long)s[0], b.seeded = (long long)s[1], b.mass = s[2];
    s += 3;
    for (double* f : {b.rest_com, b.com}) std::copy(s, s + 3, f), s += 3;
    std::copy(s, s + 9, b.aqq_inv), s += 9;
    std::copy(s, s + 81, b.aqq9_inv), s += 81;
    std::copy(s, s + 9, b.sum_mq9), s += 9;
    std::copy(s, s + 9, b.rotation), s += 9;
    std::copy(s, s + 3, b.velocity), s += 3;
  }
}

/// The particle columns with their HDF5 type and width, in one list.
template <class P, class F>
void for_each_stored_column(P& p, F&& f) {
  f("x", H5T_NATIVE_FLOAT, 3, p.x);
  f("v", H5T_NATIVE_FLOAT, 3, p.v);
  f("material", H5T_NATIVE_INT32, 1, p.material);
  f("id", H5T_NATIVE_INT64, 1, p.id);
  f("body", H5T_NATIVE_INT32, 1, p.body);
  if (p.columns.shaped) {
    f("rest", H5T_NATIVE_FLOAT, 3, p.rest);
    f("x0", H5T_NATIVE_FLOAT, 3, p.x0);
  }
  if (p.columns.thermal) f("temperature", H5T_NATIVE_FLOAT, 1, p.temperature);
  if (p.columns.affine) {
    f("affine_x", H5T_NATIVE_FLOAT, 3, p.c[0]);
    f("affine_y", H5T_NATIVE_FLOAT, 3, p.c[1]);
    f("affine_z", H5T_NATIVE_FLOAT, 3, p.c[2]);
  }
}

/// The checksum of one rank's box of a global (z, y, x) field, box[] x fastest.
std::uint64_t box_checksum(const GridView& v, const std::vector<double>& box) {
  std::uint64_t sum = 0;
  long long nx = v.hi[0] - v.lo[0], at = 0;
  for (int k = v.lo[2]; k < v.hi[2]; ++k)
    for (int j = v.lo[1]; j < v.hi[1]; ++j, at += nx)
      sum += h5::row_checksum(box.data() + at, (((long long)k * v.n[1]) + j) * v.n[0] + v.lo[0],
                              nx, sizeof(double));
  return sum;
}

/// The pressure of the owned cells, as the global (z, y, x) field's hyperslab.
void pressure_io(Simulation& sim, hid_t file, hid_t dxpl, bool write, h5::Checksums& sums) {
  const GridView& v = sim.grid.view;
  hsize_t dims[3] = {hsize_t(v.n[2]), hsize_t(v.n[1]), hsize_t(v.n[0])};
  hsize_t start[3] = {hsize_t(v.lo[2]), hsize_t(v.lo[1]), hsize_t(v.lo[0])};
  hsize_t count[3] = {hsize_t(v.hi[2] - v.lo[2]), hsize_t(v.hi[1] - v.lo[1]),
                      hsize_t(v.hi[0] - v.lo[0])};
  std::vector<double> P = sim.grid.pressure.to_host(), box(count[0] * count[1] * count[2]);
  hid_t fspace = H5Screate_simple(3, dims, nullptr);
  hid_t ds = write ? H5Dcreate2(file, "/grid/pressure", H5T_NATIVE_DOUBLE, fspace, H5P_DEFAULT,
                                H5P_DEFAULT, H5P_DEFAULT)
                   : H5Dopen2(file, "/grid/pressure", H5P_DEFAULT);
  if (ds < 0) throw std::runtime_error("no /grid/pressure");
  H5Sclose(fspace);
  fspace = H5Dget_space(ds);
  hsize_t have[3] = {0, 0, 0};
  H5Sget_simple_extent_dims(fspace, have, nullptr);
  if (!std::equal(have, have + 3, dims))
    throw std::runtime_error("/grid/pressure has another grid");
  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
  hid_t mspace = H5Screate_simple(3, count, nullptr);
  size_t n = 0;
  if (write)
    for (int k = v.lo[2]; k < v.hi[2]; ++k)
      for (int j = v.lo[1]; j < v.hi[1]; ++j)
        for (int i = v.lo[0]; i < v.hi[0]; ++i) box[n++] = P[v.idx(i, j, k)];
  herr_t e = write ? H5Dwrite(ds, H5T_NATIVE_DOUBLE, mspace, fspace, dxpl, box.data())
                   : H5Dread(ds, H5T_NATIVE_DOUBLE, mspace, fspace, dxpl, box.data());
  H5Sclose(mspace);
  H5Sclose(fspace);
  H5Dclose(ds);
  h5::check(e, "the pressure field");
  sums.add("/grid/pressure", box_checksum(v, box));
  if (write) return;
  n = 0;
  for (int k = v.lo[2]; k < v.hi[2]; ++k)
    for (int j = v.lo[1]; j < v.hi[1]; ++j)
      for (int i = v.lo[0]; i < v.hi[0]; ++i) P[v.idx(i, j, k)] = box[n++];
  sim.grid.pressure.from_host(P);
  sim.halo.gather({HaloField::at_centres(sim.grid.pressure)});
}

void reset_solvers(Simulation& sim) {
  if (sim.pressure) sim.pressure->reset();
  if (sim.heat) sim.heat->reset();
}

/// This rank's particles from rows [offset, offset + n) of the file, their
/// checksums added to `sums` (in the order of for_each_stored_column).
HostParticles read_slice(hid_t file, ParticleColumns columns, long long offset, long long n,
                         std::vector<std::uint64_t>& sums) {
  HostParticles hp;
  hp.columns = columns;
  size_t c = 0;
  for_each_stored_column(hp, [&](const char* name, hid_t type, int cols, auto& col) {
    col.resize(n);
    h5::read_rows(file, std::string("/particles/") + name, type, col.data(), offset, n, cols);
    if (sums.size() <= c) sums.resize(c + 1, 0);
    sums[c++] += h5::row_checksum(col.data(), offset, n, sizeof(col[0]));
  });
  return hp;
}

/// Keeps the particles whose cell this rank owns.
HostParticles keep_owned(const Simulation& sim, const HostParticles& all) {
  HostParticles mine;
  mine.columns = all.columns;
  const GridView& v = sim.grid.view;
  for (Index p = 0; p < all.size(); ++p) {
    const Vec3f& x = all.x[p];
    int c[3] = {int(x.x / v.h), int(x.y / v.h), int(x.z / v.h)};
    bool in = true;
    for (int a = 0; a < 3; ++a) {
      c[a] = std::min(std::max(c[a], 0), v.n[a] - 1);
      in = in && c[a] >= v.lo[a] && c[a] < v.hi[a];
    }
    if (!in) continue;
    zip_columns(mine, all, [&](auto& col, const auto& src) { col.push_back(src[p]); });
  }
  return mine;
}

/// Sources and sinks: the particles in and out, and what each rate source owes
/// short of a particle (a checkpoint from before sources holds none: 0).
void flow_io(hid_t file, Simulation& sim, bool write) {
  long long n[2] = {sim.report.emitted, sim.report.removed};
  const char* names[2] = {"emitted", "removed"};
  for (int i = 0; i < 2; ++i)
    if (write)
      h5::write_attribute(file, names[i], H5T_NATIVE_INT64, &n[i]);
    else if (!h5::read_attribute(file, names[i], H5T_NATIVE_INT64, &n[i]))
      n[i] = 0;
  sim.report.emitted = n[0], sim.report.removed = n[1];
  for (size_t i = 0; i < sim.flow.owed.size(); ++i) {
    std::string name = "source_" + std::to_string(i) + "_owed";
    double* owed = &sim.flow.owed[i];
    if (write)
      h5::write_attribute(file, name.c_str(), H5T_NATIVE_DOUBLE, owed);
    else if (!h5::read_attribute(file, name.c_str(), H5T_NATIVE_DOUBLE, owed))
      *owed = 0;
  }
}

}  // namespace

std::string checkpoint_path(const std::string& out, std::int64_t step) {
  char name[64];
  std::snprintf(name, sizeof name, "ckpt_%09lld.h5", (long long)step);
  return (fs::path(out) / "checkpoints" / name).string();
}

std::vector<std::string> checkpoints_newest_first(const std::string& out) {
  fs::path dir = fs::path(out) / "checkpoints";
  std::vector<std::string> found;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".h5" && e.path().filename().string().rfind("ckpt_", 0) == 0)
        found.push_back(e.path().string());
  std::sort(found.rbegin(), found.rend());  // ckpt_<step, 9 digits>: by name is by step
  return found;
}

std::string latest_checkpoint(const std::string& out) {
  std::vector<std::string> found = checkpoints_newest_first(out);
  return found.empty() ? "" : found.front();
}

std::string read_newest_checkpoint(Simulation& sim, const std::string& out,
                                   std::vector<std::string>& refused) {
  std::vector<std::string> found = checkpoints_newest_first(out);
  if (found.empty()) throw CheckpointError("no checkpoint in " + out + "/checkpoints");
  for (const std::string& path : found) {
    try {
      read_checkpoint(sim, path);
      return path;
    } catch (const CheckpointError& e) {
      refused.push_back(e.what());
    }
  }
  std::string all = "no checkpoint in " + out + "/checkpoints can be read:";
  for (const std::string& r : refused) all += "\n  " + r;
  throw CheckpointError(all);
}

void write_checkpoint(Simulation& sim, const std::string& out, int keep) {
  MPI_Comm comm = sim.dec.comm;
  std::string path = checkpoint_path(out, sim.step), tmp = path + ".tmp";
  if (sim.dec.rank == 0) fs::create_directories(fs::path(path).parent_path());
  MPI_Barrier(comm);
  HostParticles hp = to_host(sim.particles);
  long long n = hp.size(), offset = 0, total = 0;
  MPI_Exscan(&n, &offset, 1, MPI_LONG_LONG, MPI_SUM, comm);
  if (sim.dec.rank == 0) offset = 0;
  MPI_Allreduce(&n, &total, 1, MPI_LONG_LONG, MPI_SUM, comm);
  std::vector<long long> counts(sim.dec.size);
  MPI_Allgather(&n, 1, MPI_LONG_LONG, counts.data(), 1, MPI_LONG_LONG, comm);

  h5::writing("checkpoint", tmp, [&] {
    hid_t file = h5::open_parallel(tmp, comm, true);
    if (file < 0) throw std::runtime_error("HDF5: cannot create " + tmp);
    hid_t dxpl = H5Pcreate(H5P_DATASET_XFER);
    H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
    hid_t g = H5Gcreate2(file, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    h5::Checksums sums;
    for_each_stored_column(hp, [&](const char* name, hid_t type, int cols, auto& col) {
      h5::write_checked_rows(g, name, type, col, total, offset, n, cols, dxpl, sums);
    });
    // Every rank writes the same small tables; rank 0's rows are the ones kept
    // (and summed).
    bool first = sim.dec.rank == 0;
    auto table = [&](const char* name, const auto* data, long long rows, size_t row_bytes) {
      sums.add(name, first ? h5::row_checksum(data, 0, rows, row_bytes) : 0);
    };
    h5::write_rows(g, "rank_counts", H5T_NATIVE_INT64, counts.data(), sim.dec.size, 0,
                   first ? sim.dec.size : 0, 1, dxpl);
    table("/particles/rank_counts", counts.data(), sim.dec.size, sizeof(long long));
    // Where the cut planes were (they follow the work): a restart on as many
    // ranks takes the same boxes, and so continues bit for bit.
    std::vector<int> cuts;
    for (int a = 0; a < 3; ++a)
      cuts.insert(cuts.end(), sim.dec.counts[a].begin(), sim.dec.counts[a].end());
    long long nc = (long long)cuts.size();
    h5::write_rows(g, "cuts", H5T_NATIVE_INT, cuts.data(), nc, 0, first ? nc : 0, 1, dxpl);
    h5::write_rows(g, "rank_grid", H5T_NATIVE_INT, sim.dec.dims.data(), 3, 0, first ? 3 : 0, 1, dxpl);
    table("/particles/cuts", cuts.data(), nc, sizeof(int));
    table("/particles/rank_grid", sim.dec.dims.data(), 3, sizeof(int));
    H5Gclose(g);
    g = H5Gcreate2(file, "grid", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(g);
    pressure_io(sim, file, dxpl, true, sums);
    std::vector<double> bodies = pack_bodies(sim.bodies);
    long long nb = (long long)sim.bodies.size();
    h5::write_rows(file, "bodies", H5T_NATIVE_DOUBLE, bodies.data(), nb, 0, first ? nb : 0,
                   kBodyState, dxpl);
    table("/bodies", bodies.data(), nb, kBodyState * sizeof(double));
    sums.reduce(comm);
    sums.write(file);
    long long step = sim.step, melted = sim.report.melted, released = sim.report.released;
    int frame = sim.frame, version = kFormatVersion, ranks = sim.dec.size;
    h5::write_string(file, "format", kFormat);
    h5::write_attribute(file, "format_version", H5T_NATIVE_INT, &version);
    h5::write_string(file, "scene_hash", sim.scene.text_hash);
    write_provenance(file, sim.scene);
    h5::write_attribute(file, "time", H5T_NATIVE_DOUBLE, &sim.time);
    h5::write_attribute(file, "step", H5T_NATIVE_INT64, &step);
    h5::write_attribute(file, "frame", H5T_NATIVE_INT, &frame);
    h5::write_attribute(file, "ranks", H5T_NATIVE_INT, &ranks);
    h5::write_attribute(file, "melted", H5T_NATIVE_INT64, &melted);
    h5::write_attribute(file, "released", H5T_NATIVE_INT64, &released);
    flow_io(file, sim, true);
    H5Pclose(dxpl);
    h5::check(H5Fclose(file), "closing " + tmp);
  });
  MPI_Barrier(comm);
  if (sim.dec.rank == 0) {
    fs::rename(tmp, path);
    std::vector<std::string> all;
    for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
      if (e.path().extension() == ".h5") all.push_back(e.path().string());
    std::sort(all.begin(), all.end());
    for (size_t i = 0; i + keep < all.size(); ++i) fs::remove(all[i]);
  }
  MPI_Barrier(comm);
  reset_solvers(sim);
}

namespace {

[[noreturn]] void bad_checkpoint(const std::string& path, const std::string& why) {
  throw CheckpointError("checkpoint " + path + ": " + why);
}

/// Opens the file on every rank; HDF5's own error stack is silenced while it
/// tries (on a bad file ours says it better).
hid_t open_checkpoint(const std::string& path, MPI_Comm comm) {
  if (!fs::is_regular_file(path)) bad_checkpoint(path, "no such file");
  H5E_auto2_t old_func;
  void* old_data;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t file = h5::open_parallel(path, comm, false);
  H5Eset_auto2(H5E_DEFAULT, old_func, old_data);
  if (file < 0) bad_checkpoint(path, "not a readable HDF5 file (truncated or foreign)");
  return file;
}

/// The run's clock and counters as the checkpoint holds them.
struct CheckpointHeader {
  double time = 0;
  long long step = 0, melted = 0, released = 0;
  int frame = 0, ranks = 0;
};

/// The header, checked: a floe checkpoint of this format version, written for
/// this scene (and its --set), every attribute there.
CheckpointHeader read_header(hid_t file, const Simulation& sim, const std::string& path) {
  std::string format, hash;
  int version = 0;
  if (!h5::read_string(file, "format", format) || format != kFormat)
    bad_checkpoint(path, "not a floe checkpoint");
  if (!h5::read_attribute(file, "format_version", H5T_NATIVE_INT, &version) ||
      version < kOldestVersion || version > kFormatVersion)
    bad_checkpoint(path, "format version " + std::to_string(version) + ", this floe reads " +
                             std::to_string(kOldestVersion) + " to " +
                             std::to_string(kFormatVersion));
  if (!h5::read_string(file, "scene_hash", hash) || hash != sim.scene.text_hash)
    bad_checkpoint(path, "written for another scene (hash " + hash + ", this scene and its --set " +
                             sim.scene.text_hash + ")");
  CheckpointHeader h;
  bool ok = h5::read_attribute(file, "time", H5T_NATIVE_DOUBLE, &h.time) &&
            h5::read_attribute(file, "step", H5T_NATIVE_INT64, &h.step) &&
            h5::read_attribute(file, "frame", H5T_NATIVE_INT, &h.frame) &&
            h5::read_attribute(file, "ranks", H5T_NATIVE_INT, &h.ranks) &&
            h5::read_attribute(file, "melted", H5T_NATIVE_INT64, &h.melted) &&
            h5::read_attribute(file, "released", H5T_NATIVE_INT64, &h.released);
  if (!ok) bad_checkpoint(path, "an attribute is missing");
  return h;
}

/// A small table every rank reads whole, held against its stored checksum.
template <class T>
void verify_table(hid_t file, const char* name, const T* data, long long rows, size_t row_bytes,
                  const std::string& path) {
  h5::Checksums one;
  one.add(name, h5::row_checksum(data, 0, rows, row_bytes));
  std::string bad = one.mismatch(file);
  if (!bad.empty()) bad_checkpoint(path, "damaged: " + bad);
}

/// The rank grid a checkpoint was written on: its own record, or (floe 0.1
/// files have none) the grid this run's scene gives.
Int3 stored_rank_grid(const Simulation& sim, hid_t file, const std::string& path) {
  if (H5Lexists(file, "/particles/rank_grid", H5P_DEFAULT) <= 0) return sim.dec.dims;
  Int3 dims{0, 0, 0};
  if (h5::rows(file, "/particles/rank_grid") != 3) bad_checkpoint(path, "its rank grid is not 3 numbers");
  h5::read_rows(file, "/particles/rank_grid", H5T_NATIVE_INT, dims.data(), 0, 3, 1);
  verify_table(file, "/particles/rank_grid", dims.data(), 3, sizeof(int), path);
  if (std::min({dims[0], dims[1], dims[2]}) < 1 || dims[0] * dims[1] * dims[2] != sim.dec.size)
    bad_checkpoint(path, "its rank grid is not one of " + std::to_string(sim.dec.size) + " ranks");
  return dims;
}

/// On the rank count that wrote it, the rank grid and cut planes it stored (the
/// boxes re-cut to them), so that each rank's rows are its own again.
void take_cuts(Simulation& sim, hid_t file, const std::string& path) {
  if (H5Lexists(file, "/particles/cuts", H5P_DEFAULT) <= 0) return;
  Int3 dims = stored_rank_grid(sim, file, path);
  std::vector<int> flat(dims[0] + dims[1] + dims[2]);
  if (h5::rows(file, "/particles/cuts") != (long long)flat.size())
    bad_checkpoint(path, "its cut planes are for another rank grid");
  h5::read_rows(file, "/particles/cuts", H5T_NATIVE_INT, flat.data(), 0, (long long)flat.size(), 1);
  verify_table(file, "/particles/cuts", flat.data(), (long long)flat.size(), sizeof(int), path);
  Cuts cuts;
  for (int a = 0, at = 0; a < 3; at += dims[a], ++a) {
    cuts[a].assign(flat.begin() + at, flat.begin() + at + dims[a]);
    bool spans = *std::min_element(cuts[a].begin(), cuts[a].end()) >= 1 &&
                 std::accumulate(cuts[a].begin(), cuts[a].end(), 0) == sim.dec.cells[a];
    if (!spans) bad_checkpoint(path, "its cut planes do not span the grid");
  }
  if (dims != sim.dec.dims || cuts != sim.dec.counts) apply_cuts(sim, dims, cuts);
}

/// This rank's particles: its own rows on the rank count that wrote them;
/// on another, every rank reads all rows a block at a time and keeps its own.
/// Checked to add up to the file's rows over all ranks; the columns' checksums
/// (this rank's share of them) go into `sums`.
HostParticles read_my_particles(Simulation& sim, hid_t file, int ranks, const std::string& path,
                                h5::Checksums& sums) {
  long long total = h5::rows(file, "/particles/x");
  bool stored = h5::rows(file, "/particles/affine_x") >= 0;  // bodies: none before auto
  if (sim.particles.columns.affine != stored)
    bad_checkpoint(path, std::string("written with flip.transfer ") + (stored ? "apic" : "flip") +
                             ", which this run does not use: set it to restart from it");
  HostParticles mine;
  std::vector<std::uint64_t> partial;
  if (ranks == sim.dec.size) {
    take_cuts(sim, file, path);
    std::vector<long long> counts(ranks);
    h5::read_rows(file, "/particles/rank_counts", H5T_NATIVE_INT64, counts.data(), 0, ranks, 1);
    verify_table(file, "/particles/rank_counts", counts.data(), ranks, sizeof(long long), path);
    long long offset = 0;
    for (int r = 0; r < sim.dec.rank; ++r) offset += counts[r];
    mine = read_slice(file, sim.particles.columns, offset, counts[sim.dec.rank], partial);
  } else {
    mine.columns = sim.particles.columns;
    const long long block = 1 << 20;
    for (long long at = 0; at < total; at += block) {
      HostParticles part = keep_owned(
          sim, read_slice(file, sim.particles.columns, at, std::min(block, total - at), partial));
      zip_columns(mine, part, [](auto& col, const auto& src) {
        col.insert(col.end(), src.begin(), src.end());
      });
    }
    // Every rank read every row: rank 0's sums are the file's.
    if (sim.dec.rank != 0) std::fill(partial.begin(), partial.end(), 0);
  }
  size_t c = 0;
  for_each_stored_column(mine, [&](const char* name, hid_t, int, auto&) {
    sums.add(std::string("/particles/") + name, c < partial.size() ? partial[c] : 0);
    ++c;
  });
  long long n = mine.size(), sum = 0;
  MPI_Allreduce(&n, &sum, 1, MPI_LONG_LONG, MPI_SUM, sim.dec.comm);
  if (sum != total)
    bad_checkpoint(path, "its particles do not add up (" + std::to_string(sum) + " of " +
                             std::to_string(total) + ")");
  return mine;
}

}  // namespace

void read_checkpoint(Simulation& sim, const std::string& path) {
  hid_t file = open_checkpoint(path, sim.dec.comm);
  struct Closer {
    hid_t f;
    ~Closer() { H5Fclose(f); }
  } closer{file};
  CheckpointHeader h = read_header(file, sim, path);
  try {
    h5::Checksums sums;
    HostParticles mine = read_my_particles(sim, file, h.ranks, path, sums);
    long long nb = h5::rows(file, "/bodies");
    if (nb != (long long)sim.bodies.size()) bad_checkpoint(path, "it has another number of bodies");
    std::vector<double> bodies(nb * kBodyState);
    h5::read_rows(file, "/bodies", H5T_NATIVE_DOUBLE, bodies.data(), 0, nb, kBodyState);
    verify_table(file, "/bodies", bodies.data(), nb, kBodyState * sizeof(double), path);
    hid_t dxpl = H5Pcreate(H5P_DATASET_XFER);
    pressure_io(sim, file, dxpl, false, sums);
    H5Pclose(dxpl);
    // Nothing of the state is taken before every dataset is found whole.
    sums.reduce(sim.dec.comm);
    std::string bad = sums.mismatch(file);
    if (!bad.empty()) bad_checkpoint(path, "damaged: " + bad);
    sim.particles.resize(0);
    append_particles(sim.particles, mine);
    unpack_bodies(bodies, sim.bodies);
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    bad_checkpoint(path, e.what());
  }
  sim.time = h.time;
  sim.step = h.step;
  sim.frame = h.frame;
  sim.report.melted = h.melted;
  sim.report.released = h.released;
  flow_io(file, sim, false);
  reset_solvers(sim);
  build_level_set(sim, 0.0);
}

}  // namespace floe
