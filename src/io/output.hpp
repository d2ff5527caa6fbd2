// Output: one HDF5 file per frame written collectively by all ranks, an XDMF
// index that ParaView and VisIt open as a time series, and the per-step
// diagnostics CSV. Every file is written under a temporary name and renamed.
#pragma once
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "model/particles.hpp"
#include "io/probes.hpp"
#include "state/simulation.hpp"

namespace floe {

/// \brief The layout of frame files: 1 (floe 0.1: particles), 2 (adds /fields
/// and this number as the attribute format_version).
constexpr int kFrameFormat = 2;

/// \brief Writes OUT/frames/frame_NNNNNN.h5 for the current state (collective)
/// and rewrites OUT/floe.xdmf with every frame so far (rank 0). The state is
/// copied to the host in the step loop; with output.background the file is
/// written by a thread of its own while the next steps run, one frame in
/// flight, where MPI allows threads (MPI_THREAD_MULTIPLE).
/// HDF5 is not thread-safe: wait() before any other HDF5 call (checkpoints,
/// reading a frame back).
class FrameWriter {
 public:
  FrameWriter(const Simulation& sim, const std::string& dir);
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;
  void write(Simulation& sim, int frame);
  /// \brief Until the frame in flight is in its file (collective); rethrows its error.
  void wait();
  std::string frame_path(int frame) const;
  /// \brief A restarted run: frames 0..last already on disk join the index.
  void resume(int last);
  bool background() const { return background_; }
  int frames() const { return frames_; }
  /// Seconds the step loop spent on frames (copies, waits) and the writes took.
  double waited() const { return waited_; }
  double writing() const { return writing_; }

 private:
  /// What a frame holds, copied out of the simulation.
  struct Snapshot {
    int frame = 0;
    double time = 0;
    long long step = 0, offset = 0, total = 0;
    HostParticles particles;
    int lo[3] = {0, 0, 0}, count[3] = {0, 0, 0};
    std::vector<CellField> fields;
  };
  Snapshot snapshot(Simulation& sim, int frame) const;
  void write_snapshot(const Snapshot& shot);
  void write_xdmf() const;
  std::string dir_;
  const Scene* scene_;
  MPI_Comm comm_ = MPI_COMM_NULL;  // the writer's own, so its collectives never meet the step's
  int rank_ = 0;
  bool has_bodies_ = false, has_heat_ = false, background_ = false;
  struct Entry {
    int frame;
    double time;
    long long particles;
  };
  std::vector<Entry> written_;
  std::thread worker_;
  std::exception_ptr failure_;
  int frames_ = 0;
  double waited_ = 0, writing_ = 0;
};

/// \brief A CSV of rows added as the run goes; rank 0 keeps the rows and
/// rewrites the file (through a temporary name) on flush.
class DiagnosticsLog {
 public:
  DiagnosticsLog(const std::string& path, int rank, std::string columns = header());
  void add(const std::string& row);
  void flush() const;
  /// \brief A restarted run: keeps the file's rows of steps up to `step`.
  void resume(long long step);
  /// The columns of diagnostics.csv.
  static const char* header();
  /// The columns of bodies.csv: one row per body per step.
  static const char* body_header();

 private:
  std::string path_;
  int rank_;
  std::string header_;
  std::vector<std::string> rows_;
};

/// \brief Writes text to path through path.tmp and a rename.
void write_file_atomically(const std::string& path, const std::string& text);

/// \brief Reads one frame back (all particles, on the calling rank alone).
/// Material kinds in frames, so tools that read them tell the phases apart.
enum MaterialKind : int { kKindLiquid = 0, kKindSolid = 1, kKindImmiscible = 2, kKindAir = 3 };

struct FrameData {
  double time = 0;
  long long step = 0;
  std::vector<float> position, velocity;  // N x 3
  std::vector<int> material;
  std::vector<long long> id;
  std::vector<int> body;           // empty without bodies
  std::vector<float> temperature;  // empty without heat
  std::vector<int> material_kind;  // MaterialKind per material
  std::vector<double> obstacles;   // static boxes: lo x, y, z, hi x, y, z each (6 per box)
  std::vector<double> obstacle_vertices;  // the mesh obstacles, placed: V x 3, m
  std::vector<int> obstacle_triangles;    // T x 3 indices into them
  double domain[3] = {0, 0, 0};    // m
  double spacing = 0;              // particle spacing h / cbrt(particles per cell), m
};
FrameData read_frame(const std::string& path);

}  // namespace floe
