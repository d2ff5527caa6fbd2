#include "io/output.hpp"

#include "model/mesh.hpp"

#include "io/hdf5_io.hpp"
#include "io/probes.hpp"
#include "io/provenance.hpp"

#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace floe {

namespace fs = std::filesystem;

void write_file_atomically(const std::string& path, const std::string& text) {
  std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  fs::rename(tmp, path);
}

FrameWriter::FrameWriter(const Simulation& sim, const std::string& dir)
    : dir_(dir), scene_(&sim.scene) {
  rank_ = sim.dec.rank;
  MPI_Comm_dup(sim.dec.comm, &comm_);
  int level = MPI_THREAD_SINGLE;
  MPI_Query_thread(&level);
  background_ = sim.scene.output.background && level == MPI_THREAD_MULTIPLE;
  if (sim.scene.output.background && !background_ && rank_ == 0)
    std::fprintf(stderr, "floe: output.background: this MPI gives no MPI_THREAD_MULTIPLE; "
                         "frames are written in the step loop\n");
  has_bodies_ = !sim.bodies.empty();
  has_heat_ = sim.scene.heat.on;
  if (rank_ == 0) fs::create_directories(fs::path(dir) / "frames");
  MPI_Barrier(sim.dec.comm);
}

std::string FrameWriter::frame_path(int frame) const {
  char name[64];
  std::snprintf(name, sizeof name, "frame_%06d.h5", frame);
  return (fs::path(dir_) / "frames" / name).string();
}

namespace {
/// What readers of a frame need of the scene: domain, particle spacing, material kinds.
void write_scene_facts(hid_t file, const Scene& s) {
  double spacing = s.particle_spacing();
  h5::write_array_attribute(file, "domain_size", H5T_NATIVE_DOUBLE, s.size.data(), 3);
  h5::write_attribute(file, "particle_spacing", H5T_NATIVE_DOUBLE, &spacing);
  // The static boxes, for pictures: one row lo x, y, z, hi x, y, z each.
  if (!s.obstacles.empty()) {
    std::vector<double> boxes;
    for (const Shape& o : s.obstacles)
      boxes.insert(boxes.end(), {o.lo[0], o.lo[1], o.lo[2], o.hi[0], o.hi[1], o.hi[2]});
    h5::write_array_attribute(file, "obstacles", H5T_NATIVE_DOUBLE, boxes.data(),
                              s.obstacles.size(), 6);
  }
  std::vector<int> kind;
  for (const Material& m : s.materials)
    kind.push_back(m.air          ? kKindAir
                   : m.solid      ? kKindSolid
                   : m.immiscible ? kKindImmiscible
                                  : kKindLiquid);
  h5::write_array_attribute(file, "material_kind", H5T_NATIVE_INT, kind.data(), kind.size());
}

/// The mesh obstacles as one mesh, where they are at `time`, for pictures (rank
/// 0 writes the rows).
void write_obstacle_meshes(hid_t file, const Scene& s, double time, int rank, hid_t dxpl) {
  std::vector<double> xyz;
  std::vector<int> tri;
  for (const Collider& c : s.colliders) {
    int first = int(xyz.size() / 3);
    Pose pose = c.motion.at(time);  // where it is at the frame's time
    for (const auto& v : c.shape.mesh->vertices) {
      Vec3 at = pose.apply(v);
      xyz.insert(xyz.end(), at.begin(), at.end());
    }
    for (const auto& t : c.shape.mesh->triangles)
      tri.insert(tri.end(), {first + t[0], first + t[1], first + t[2]});
  }
  long long nv = (long long)xyz.size() / 3, nt = (long long)tri.size() / 3;
  hid_t g = H5Gcreate2(file, "obstacle_mesh", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  h5::write_rows(g, "vertices", H5T_NATIVE_DOUBLE, xyz.data(), nv, 0, rank == 0 ? nv : 0, 3, dxpl);
  h5::write_rows(g, "triangles", H5T_NATIVE_INT, tri.data(), nt, 0, rank == 0 ? nt : 0, 3, dxpl);
  H5Gclose(g);
}
}  // namespace

FrameWriter::Snapshot FrameWriter::snapshot(Simulation& sim, int frame) const {
  Snapshot shot;
  shot.frame = frame;
  shot.time = sim.time;
  shot.step = sim.step;
  shot.particles = to_host(sim.particles);
  long long n = shot.particles.size();
  MPI_Exscan(&n, &shot.offset, 1, MPI_LONG_LONG, MPI_SUM, sim.dec.comm);
  if (sim.dec.rank == 0) shot.offset = 0;
  MPI_Allreduce(&n, &shot.total, 1, MPI_LONG_LONG, MPI_SUM, sim.dec.comm);
  const GridView& v = sim.grid.view;
  for (int a = 0; a < 3; ++a) shot.lo[a] = v.lo[a], shot.count[a] = v.hi[a] - v.lo[a];
  for (const std::string& name : scene_->output.fields) shot.fields.push_back(cell_field(sim, name));
  return shot;
}

void FrameWriter::write(Simulation& sim, int frame) {
  wait();
  double t0 = MPI_Wtime();
  auto shot = std::make_shared<Snapshot>(snapshot(sim, frame));
  if (!background_) {
    write_snapshot(*shot);
    waited_ += MPI_Wtime() - t0;
    ++frames_;
    return;
  }
  // The step loop goes on while this rank's share goes to the file: one frame
  // in flight, on a communicator of its own (MPI_THREAD_MULTIPLE).
  worker_ = std::thread([this, shot] {
    try {
      write_snapshot(*shot);
    } catch (...) {
      failure_ = std::current_exception();
    }
  });
  waited_ += MPI_Wtime() - t0;
  ++frames_;
}

void FrameWriter::wait() {
  double t0 = MPI_Wtime();
  if (worker_.joinable()) worker_.join();
  waited_ += MPI_Wtime() - t0;
  if (failure_) {
    std::exception_ptr e = failure_;
    failure_ = nullptr;
    std::rethrow_exception(e);
  }
}

FrameWriter::~FrameWriter() {
  if (worker_.joinable()) worker_.join();
  if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
}

void FrameWriter::write_snapshot(const Snapshot& shot) {
  double t0 = MPI_Wtime();
  const HostParticles& hp = shot.particles;
  const long long n = hp.size(), offset = shot.offset, total = shot.total;
  std::string final_path = frame_path(shot.frame), tmp = final_path + ".tmp";
  h5::writing("frame", tmp, [&] {
    hid_t file = h5::open_parallel(tmp, comm_, true);
    if (file < 0) throw std::runtime_error("HDF5: cannot create " + tmp);
    hid_t dxpl = H5Pcreate(H5P_DATASET_XFER);
    H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
    hid_t g = H5Gcreate2(file, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    // Each particle column with its checksum (h5::Checksums), which read_frame verifies.
    h5::Checksums sums;
    auto column = [&](const char* name, hid_t type, const auto& col, int cols) {
      h5::write_checked_rows(g, name, type, col, total, offset, n, cols, dxpl, sums);
    };
    column("position", H5T_NATIVE_FLOAT, hp.x, 3);
    column("velocity", H5T_NATIVE_FLOAT, hp.v, 3);
    column("material", H5T_NATIVE_INT32, hp.material, 1);
    column("id", H5T_NATIVE_INT64, hp.id, 1);
    if (has_bodies_) column("body", H5T_NATIVE_INT32, hp.body, 1);
    if (has_heat_) column("temperature", H5T_NATIVE_FLOAT, hp.temperature, 1);
    H5Gclose(g);
    sums.reduce(comm_);
    sums.write(file);
    if (!shot.fields.empty()) {
      // Cell-centred fields, each rank its box: ParaView shows them beside the particles.
      g = H5Gcreate2(file, "fields", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      for (const CellField& f : shot.fields)
        h5::write_box(g, f.name.c_str(), f.values.data(), scene_->cells.data(), shot.lo, shot.count,
                      f.components, dxpl);
      H5Gclose(g);
    }
    if (!scene_->colliders.empty()) write_obstacle_meshes(file, *scene_, shot.time, rank_, dxpl);
    long long step = shot.step;
    h5::write_attribute(file, "time", H5T_NATIVE_DOUBLE, &shot.time);
    h5::write_attribute(file, "step", H5T_NATIVE_INT64, &step);
    h5::write_string(file, "scene_hash", scene_->text_hash);
    h5::write_string(file, "version", "floe 0.1.0");
    int format = kFrameFormat;
    h5::write_attribute(file, "format_version", H5T_NATIVE_INT, &format);
    write_provenance(file, *scene_);
    write_scene_facts(file, *scene_);
    H5Pclose(dxpl);
    h5::check(H5Fclose(file), "H5Fclose");
  });
  MPI_Barrier(comm_);
  if (rank_ == 0) {
    fs::rename(tmp, final_path);
    written_.push_back({shot.frame, shot.time, total});
    write_xdmf();
  }
  MPI_Barrier(comm_);
  writing_ += MPI_Wtime() - t0;
}

void FrameWriter::resume(int last) {
  if (rank_ != 0) return;
  for (int f = 0; f <= last; ++f) {
    std::string path = frame_path(f);
    if (!fs::exists(path)) continue;
    hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0) continue;
    double time = 0;
    h5::read_attribute(file, "time", H5T_NATIVE_DOUBLE, &time);
    written_.push_back({f, time, h5::rows(file, "/particles/position")});
    H5Fclose(file);
  }
}

void FrameWriter::write_xdmf() const {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Entry& e : written_) {
    std::string h5 = fs::path(frame_path(e.frame)).lexically_relative(dir_).string();
    x << "   <Grid Name=\"frame\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << e.time << "\"/>\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << e.particles << "\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">\n"
      << "     <DataItem Dimensions=\"" << e.particles
      << " 3\" NumberType=\"Float\" Precision=\"4\" Format=\"HDF\">" << h5
      << ":/particles/position</DataItem>\n    </Geometry>\n"
      << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n"
      << "     <DataItem Dimensions=\"" << e.particles
      << " 3\" NumberType=\"Float\" Precision=\"4\" Format=\"HDF\">" << h5
      << ":/particles/velocity</DataItem>\n    </Attribute>\n"
      << "    <Attribute Name=\"material\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << "     <DataItem Dimensions=\"" << e.particles
      << "\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">" << h5
      << ":/particles/material</DataItem>\n    </Attribute>\n";
    for (const char* extra : {"body", "temperature"}) {
      bool present = std::string(extra) == "body" ? has_bodies_ : has_heat_;
      if (!present) continue;
      x << "    <Attribute Name=\"" << extra << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        << "     <DataItem Dimensions=\"" << e.particles << "\" NumberType=\""
        << (std::string(extra) == "body" ? "Int" : "Float") << "\" Precision=\"4\" Format=\"HDF\">"
        << h5 << ":/particles/" << extra << "</DataItem>\n    </Attribute>\n";
    }
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n";
  const std::vector<std::string>& fields = scene_->output.fields;
  if (!fields.empty()) {
    // The grid: n cells of side h, so n + 1 nodes per axis (z first in XDMF).
    const std::array<int, 3>& n = scene_->cells;
    const double h = scene_->h;
    std::ostringstream nodes, cells;
    nodes << n[2] + 1 << ' ' << n[1] + 1 << ' ' << n[0] + 1;
    cells << n[2] << ' ' << n[1] << ' ' << n[0];
    x << "  <Grid Name=\"fields\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const Entry& e : written_) {
      std::string h5 = fs::path(frame_path(e.frame)).lexically_relative(dir_).string();
      x << "   <Grid Name=\"grid\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << e.time << "\"/>\n"
        << "    <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << nodes.str() << "\"/>\n"
        << "    <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
        << "     <DataItem Dimensions=\"3\" Format=\"XML\">0 0 0</DataItem>\n"
        << "     <DataItem Dimensions=\"3\" Format=\"XML\">" << h << ' ' << h << ' ' << h
        << "</DataItem>\n    </Geometry>\n";
      for (const std::string& name : fields) {
        bool vec = name == "velocity";
        x << "    <Attribute Name=\"" << name << "\" AttributeType=\""
          << (vec ? "Vector" : "Scalar") << "\" Center=\"Cell\">\n     <DataItem Dimensions=\""
          << cells.str() << (vec ? " 3" : "")
          << "\" NumberType=\"Float\" Precision=\"4\" Format=\"HDF\">" << h5 << ":/fields/" << name
          << "</DataItem>\n    </Attribute>\n";
      }
      x << "   </Grid>\n";
    }
    x << "  </Grid>\n";
  }
  x << " </Domain>\n</Xdmf>\n";
  write_file_atomically((fs::path(dir_) / "floe.xdmf").string(), x.str());
}

DiagnosticsLog::DiagnosticsLog(const std::string& path, int rank, std::string columns)
    : path_(path), rank_(rank), header_(std::move(columns)) {}

const char* DiagnosticsLog::body_header() {
  return "step,time,body,members,cx,cy,cz,lx,ly,lz,kinetic_energy";
}

const char* DiagnosticsLog::header() {
  return "step,time,dt,particles,liquid_volume,kinetic_energy,pressure_iterations,"
         "pressure_residual,step_ms,melted,heat,released,max_speed,particle_imbalance,"
         "filled_volume,density_iterations,emitted_volume,removed_volume";
}

void DiagnosticsLog::resume(long long step) {
  if (rank_ != 0) return;
  std::ifstream in(path_);
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line))
    if (!line.empty() && std::stoll(line.substr(0, line.find(','))) <= step) rows_.push_back(line);
}

void DiagnosticsLog::add(const std::string& row) {
  if (rank_ == 0) rows_.push_back(row);
}

void DiagnosticsLog::flush() const {
  if (rank_ != 0) return;
  std::string text = header_ + "\n";
  for (const std::string& r : rows_) text += r + "\n";
  write_file_atomically(path_, text);
}

FrameData read_frame(const std::string& path) {
  FrameData d;
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("cannot open frame " + path);
  // Frames of floe 0.1 carry the version text and no format number (format 1).
  std::string version;
  int format = 1;
  if (!h5::read_string(file, "version", version) || version.rfind("floe ", 0) != 0) {
    H5Fclose(file);
    throw std::runtime_error(path + ": not a floe frame (no 'version' attribute naming floe)");
  }
  h5::read_attribute(file, "format_version", H5T_NATIVE_INT, &format);
  if (format < 1 || format > kFrameFormat) {
    H5Fclose(file);
    throw std::runtime_error(path + ": frame format " + std::to_string(format) + " (" + version +
                             "); this floe reads formats 1 to " + std::to_string(kFrameFormat));
  }
  h5::Checksums sums;  // frames of floe before checksums carry none: nothing to verify
  auto read = [&](const char* name, hid_t type, auto& vec, int cols) {
    hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
    if (ds < 0) throw std::runtime_error(path + ": no dataset " + name);
    hid_t sp = H5Dget_space(ds);
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(sp, dims, nullptr);
    vec.resize(dims[0] * cols);
    if (dims[0] > 0) h5::check(H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, vec.data()), name);
    H5Sclose(sp);
    H5Dclose(ds);
    sums.add(name, h5::row_checksum(vec.data(), 0, (long long)dims[0], cols * sizeof(vec[0])));
  };
  read("/particles/position", H5T_NATIVE_FLOAT, d.position, 3);
  read("/particles/velocity", H5T_NATIVE_FLOAT, d.velocity, 3);
  read("/particles/material", H5T_NATIVE_INT32, d.material, 1);
  read("/particles/id", H5T_NATIVE_INT64, d.id, 1);
  if (h5::rows(file, "/particles/body") >= 0) read("/particles/body", H5T_NATIVE_INT32, d.body, 1);
  if (h5::rows(file, "/particles/temperature") >= 0)
    read("/particles/temperature", H5T_NATIVE_FLOAT, d.temperature, 1);
  std::string bad = sums.mismatch(file);
  if (!bad.empty()) {
    H5Fclose(file);
    throw std::runtime_error(path + ": damaged: " + bad);
  }
  h5::read_attribute(file, "domain_size", H5T_NATIVE_DOUBLE, d.domain);
  h5::read_attribute(file, "particle_spacing", H5T_NATIVE_DOUBLE, &d.spacing);
  d.obstacles = h5::read_array_attribute<double>(file, "obstacles", H5T_NATIVE_DOUBLE);
  long long nv = h5::rows(file, "/obstacle_mesh/vertices"), nt = h5::rows(file, "/obstacle_mesh/triangles");
  if (nv > 0 && nt > 0) {
    d.obstacle_vertices.resize(3 * nv);
    d.obstacle_triangles.resize(3 * nt);
    h5::read_rows(file, "/obstacle_mesh/vertices", H5T_NATIVE_DOUBLE, d.obstacle_vertices.data(), 0, nv, 3);
    h5::read_rows(file, "/obstacle_mesh/triangles", H5T_NATIVE_INT, d.obstacle_triangles.data(), 0, nt, 3);
  }
  d.material_kind = h5::read_array_attribute<int>(file, "material_kind", H5T_NATIVE_INT);
  hid_t at = H5Aopen(file, "time", H5P_DEFAULT);
  H5Aread(at, H5T_NATIVE_DOUBLE, &d.time);
  H5Aclose(at);
  at = H5Aopen(file, "step", H5P_DEFAULT);
  H5Aread(at, H5T_NATIVE_INT64, &d.step);
  H5Aclose(at);
  H5Fclose(file);
  return d;
}

}  // namespace floe
