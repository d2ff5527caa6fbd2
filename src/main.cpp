// floe: the command line.
#include <petscsys.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "decomposition/decomposition.hpp"
#include "driver/args.hpp"
#include "io/checkpoint.hpp"
#include "io/output_lock.hpp"
#include "driver/preflight.hpp"
#include "driver/pipeline.hpp"
#include "io/provenance.hpp"
#include "driver/run.hpp"
#include "model/scene.hpp"
#include "setup/make_simulation.hpp"
#include "setup/scene_file.hpp"
#include "state/simulation.hpp"
#include "io/render.hpp"
#include "tools/study.hpp"
#include "tools/surface.hpp"

namespace {

const char* kUsage =
    "usage: floe run SCENE [options] [PETSc options]\n"
    "       floe study STUDY [--out DIR] [--backend NAME]\n"
    "       floe mesh OUT [--smooth N]    surfaces of every frame, fluid and solid apart,\n"
    "                                     smoothed N iterations (default 8; 0: none),\n"
    "                                     and the mesh obstacles where the frame has them\n"
    "       floe render OUT [--color material|body|temperature|speed] [--surface]\n"
    "                       [--size WxH] [--fps N] [--camera EX,EY,EZ,TX,TY,TZ]\n"
    "\n"
    "  --out DIR             output directory (default: the scene's output.directory)\n"
    "  --set KEY.PATH=VALUE  override a scene value, e.g. --set time.frames=10 (repeatable)\n"
    "  --backend NAME        cpu, cuda or auto (default auto: cuda when a GPU is visible)\n"
    "  --dry-run             check the scene, print the stage list, run nothing\n"
    "  --steps N             stop after N steps\n"
    "  --quiet               no progress lines\n"
    "  --no-frames           write the logs but no particle frames (benchmarks)\n"
    "  --check               check the invariants after every step (slow; stops at the first "
    "break)\n"
    "  --preview N           every N written frames, OUT/preview.png shows the newest\n"
    "  --restart CKPT        continue from a checkpoint file, or from the newest one in a\n"
    "                        directory's checkpoints/ (e.g. --restart out/scene)\n"

    "  -pressure_...         any PETSc option for the pressure solver, e.g.\n"
    "                        -pressure_ksp_monitor -pressure_pc_type hypre\n"
    "\n"
    "SIGTERM or SIGINT: the step finishes, a checkpoint is written, floe exits with 75.\n"
    "\n"
    "floe --help | --version\n";

/// The exit code of a run stopped by a signal after writing its checkpoint
/// (EX_TEMPFAIL: a job chain requeues on it).
constexpr int kStoppedWithCheckpoint = 75;

void on_signal(int sig) {
  floe::request_stop(sig);
}

int local_rank() {
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int r = 0;
  MPI_Comm_rank(node, &r);
  MPI_Comm_free(&node);
  return r;
}

int study_command(const floe::Args& args, int rank) {
  floe::StudySpec spec = floe::load_study(args.scene);
  std::string out = args.out.empty() ? "out/study" : args.out;
  if (rank == 0)
    std::printf("floe study: %s, %zu points of %s\n", spec.file.c_str(),
                floe::study_points(spec).size(), spec.scene.c_str());
  std::string csv = floe::run_study(spec, out, MPI_COMM_WORLD, args.backend);
  if (rank == 0) std::printf("floe study: wrote %s and %s/study.md\n", csv.c_str(), out.c_str());
  return 0;
}

/// floe render's options from the command line.
floe::RenderOptions render_options(const floe::Args& a) {
  floe::RenderOptions o;
  o.color = a.color;
  if (o.color != "material" && o.color != "body" && o.color != "temperature" && o.color != "speed")
    throw std::invalid_argument("--color takes material, body, temperature or speed");
  o.surface = a.surface;
  o.fps = a.fps;
  if (o.fps < 1 || o.fps > 240)
    throw std::invalid_argument("--fps takes 1 to 240 frames per second");
  if (!a.size.empty() && std::sscanf(a.size.c_str(), "%dx%d", &o.width, &o.height) != 2)
    throw std::invalid_argument("--size takes WxH, e.g. 1280x720");
  if (!a.camera.empty()) {
    floe::Camera& c = o.camera;
    if (std::sscanf(a.camera.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &c.eye[0], &c.eye[1], &c.eye[2],
                    &c.target[0], &c.target[1], &c.target[2]) != 6)
      throw std::invalid_argument("--camera takes EX,EY,EZ,TX,TY,TZ (eye, then target, m)");
    c.width = o.width, c.height = o.height;
    o.has_camera = true;
  }
  return o;
}

int mesh_command(const floe::Args& args, int rank) {
  int n = floe::mesh_frames(args.scene, MPI_COMM_WORLD,
                            args.smooth < 0 ? floe::kDefaultSmooth : args.smooth);
  if (rank == 0) std::printf("floe mesh: %d surfaces in %s/meshes\n", n, args.scene.c_str());
  return 0;
}

int render_command(const floe::Args& args, int rank) {
  int n = floe::render_frames(args.scene, render_options(args), MPI_COMM_WORLD);
  if (rank == 0) std::printf("floe render: %d pictures in %s/render\n", n, args.scene.c_str());
  return 0;
}

/// --dry-run: the scene checked and the stage list printed.
void print_dry_run(const floe::Scene& scene, int size) {
  std::printf("scene %s: %d x %d x %d cells of %g m, %d material(s), %d fluid block(s)\n",
              scene.file.c_str(), scene.cells[0], scene.cells[1], scene.cells[2], scene.h,
              int(scene.materials.size()), int(scene.fluids.size()));
  const char* how = scene.flip.transfer == floe::Transfer::automatic
                        ? (scene.bodies.empty() ? " (auto: no bodies)" : " (auto: the scene has bodies)")
                        : "";
  std::printf("transfer: %s%s\n", scene.affine() ? "APIC" : "FLIP", how);
  const char* faces[] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
  for (size_t i = 0; i < scene.sources.size(); ++i) {
    const floe::SourceSpec& src = scene.sources[i];
    std::string rate = src.rate > 0 ? std::to_string(src.rate) + " m^3/s" : "kept full";
    std::printf("source %zu: %s, %s, velocity (%g, %g, %g) m/s, from %g s%s (stage emit)\n", i,
                scene.materials[src.material].name.c_str(), rate.c_str(), src.velocity[0],
                src.velocity[1], src.velocity[2], src.start,
                src.end < 1e300 ? (" to " + std::to_string(src.end) + " s").c_str() : "");
  }
  for (size_t i = 0; i < scene.sinks.size(); ++i) std::printf("sink %zu (stage drain)\n", i);
  if (!scene.colliders.empty()) {
    int moving = 0;
    for (const floe::Collider& c : scene.colliders) moving += c.moves();
    std::printf("%zu mesh obstacle(s), %d moving (stage move_obstacles): solid cells, particles "
                "kept out\n",
                scene.colliders.size(), moving);
  }
  for (int f = 0; f < 6; ++f)
    if (scene.open[f]) std::printf("open face %s: pressure 0 past it (stage drain)\n", faces[f]);
  std::printf("stages of one substep on %d rank(s):\n", size);
  int n = 1;
  for (const floe::Stage& s : floe::build_pipeline(scene, size))
    std::printf("  %2d  %-22s %s\n", n++, s.name, s.paper);
}

/// --restart: a checkpoint file, or the newest in a directory's checkpoints/.
void restart_from(floe::Simulation& sim, const std::string& given, int rank) {
  std::string path = given;
  if (std::filesystem::is_directory(path)) {
    std::vector<std::string> refused;
    path = floe::read_newest_checkpoint(sim, given, refused);
    if (rank == 0)
      for (const std::string& r : refused)
        std::printf("floe: refused %s; taking the one before it\n", r.c_str());
  } else {
    floe::read_checkpoint(sim, path);
  }
  if (rank == 0)
    std::printf("floe: restarting from %s at step %lld, t = %g s\n", path.c_str(),
                (long long)sim.step, sim.time);
}

/// The head of the log: what made the run (provenance), then what it runs.
void print_header(const floe::Simulation& sim, long long particles) {
  const floe::Scene& scene = sim.scene;
  std::fputs(floe::provenance().c_str(), stdout);
  std::printf(
      "floe: %s, %lld particles, %d x %d x %d cells, %d rank(s) as %d x %d x %d, "
      "backend %s, pressure CG + %s\n",
      scene.file.c_str(), particles, scene.cells[0], scene.cells[1], scene.cells[2], sim.dec.size,
      sim.dec.dims[0], sim.dec.dims[1], sim.dec.dims[2],
      floe::backend_name(sim.exec.backend).c_str(), scene.pressure.solver.c_str());
  if (sim.exec.on_device() && sim.dec.size > 1)
    std::printf("floe: halo rounds %s\n", sim.halo.path().c_str());
}

floe::RunOptions run_options(const floe::Args& args) {
  floe::RunOptions opt;
  opt.out = args.out;
  opt.quiet = args.quiet;
  opt.frames = !args.no_frames;
  opt.check = args.check;
  opt.max_steps = args.steps;
  opt.resumed = !args.restart.empty();
  opt.preview = args.preview;
  return opt;
}

/// The end of the log: volumes, the stage table, the frames' cost, the memory peak.
void print_summary(const floe::Simulation& sim, const floe::RunSummary& s,
                   const std::string& table) {
  std::printf(
      "done: %lld steps in %.2f s; liquid volume %.6g -> %.6g m^3, filled %.6g -> %.6g m^3 "
      "(%+.3f %%)\n",
      (long long)s.steps, s.wall_seconds, s.start.liquid_volume, s.end.liquid_volume,
      s.start.filled_volume, s.end.filled_volume,
      s.start.filled_volume > 0 ? 100 * (s.end.filled_volume / s.start.filled_volume - 1) : 0.0);
  std::printf("%s", table.c_str());
  if (s.frames_written > 0)
    std::printf("frames: %d written, %.3f s each %s; the steps waited %.3f s a frame\n",
                s.frames_written, s.frame_seconds / s.frames_written,
                s.frames_in_background ? "in the background" : "in the step loop",
                s.frame_wait_seconds / s.frames_written);
  double peak = double(floe::memory::peak_bytes(sim.exec.backend));
  double n = double(s.end.particles > 0 ? s.end.particles : 1) / sim.dec.size;
  std::printf("memory: peak %.1f MiB of %s memory on rank 0 (%.0f bytes per particle), in %s\n",
              peak / (1 << 20), sim.exec.on_device() ? "device" : "host", peak / n,
              s.clock.peak_stage.c_str());
}

int simulate_command(const floe::Args& args, int rank) {
  floe::Scene scene = floe::load_scene(args.scene, args.sets);
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  floe::check_rank_grid(scene, size, floe::kGhost + 1);
  if (args.dry_run) {
    floe::check_fits(scene, size, floe::make_exec("cpu", 0), MPI_COMM_WORLD);
    if (rank == 0) print_dry_run(scene, size);
    return 0;
  }
  floe::Exec ex = floe::make_exec(args.backend, local_rank());
  floe::check_fits(scene, size, ex, MPI_COMM_WORLD);  // before any rank allocates
  floe::Simulation sim = floe::make_simulation(scene, MPI_COMM_WORLD, ex);
  if (!args.restart.empty()) restart_from(sim, args.restart, rank);
  if (sim.frame >= scene.time.frames) {
    // A job chain may requeue a run that already reached its end: nothing to do.
    if (rank == 0)
      std::printf(
          "floe: the run already reached its last frame (%d of time.frames = %d) at "
          "t = %g s; nothing to do\n",
          sim.frame, scene.time.frames, sim.time);
    return 0;
  }
  floe::Totals t0 = floe::measure(sim);
  if (rank == 0) print_header(sim, (long long)t0.particles);
  floe::RunSummary s = floe::run(sim, run_options(args));
  if (s.stopped_by) {
    if (rank == 0)
      std::printf("floe: stopped by signal %d after step %lld; checkpoint %s\n", s.stopped_by,
                  (long long)sim.step, s.checkpoint.c_str());
    return kStoppedWithCheckpoint;
  }
  std::string table = floe::stage_table(sim, s);  // collective: every rank takes part
  if (rank == 0) print_summary(sim, s, table);
  return 0;
}

int run_command(const floe::Args& args, int rank) {
  if (args.command == "study") return study_command(args, rank);
  if (args.command == "mesh") return mesh_command(args, rank);
  if (args.command == "render") return render_command(args, rank);
  return simulate_command(args, rank);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (!std::strcmp(argv[i], "--version")) {
      std::fputs(floe::provenance().c_str(), stdout);
      return 0;
    }
  }
  for (int i = 0; i < argc; ++i) floe::command_line() += (i ? " " : "") + std::string(argv[i]);
  std::vector<char*> ours, petsc;
  floe::split_args(argc, argv, ours, petsc);
  int pargc = int(petsc.size()) - 1;  // the terminating null is not an argument
  char** pargv = petsc.data();
  // Threads may call MPI (frames are written by a thread of their own), and
  // MPI comes up before PETSc so that PETSc does not start it single-threaded.
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(&pargc, &pargv, MPI_THREAD_MULTIPLE, &provided);
  if (PetscInitialize(&pargc, &pargv, nullptr, nullptr)) return 1;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // After PETSc, whose own handlers would abort: a stop request finishes the step.
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  int code = 0;
  try {
    code = run_command(floe::parse_args(ours), rank);
  } catch (const floe::CheckpointError& e) {
    if (rank == 0) std::fprintf(stderr, "floe: %s\n", e.what());
    code = 2;
  } catch (const floe::OutputBusy& e) {
    if (rank == 0) std::fprintf(stderr, "floe: %s\n", e.what());
    code = 2;
  } catch (const floe::SceneError& e) {
    if (rank == 0) std::fprintf(stderr, "floe: scene error: %s\n", e.what());
    code = 2;
  } catch (const std::invalid_argument& e) {
    if (rank == 0) std::fprintf(stderr, "floe: %s\n%s", e.what(), kUsage);
    code = 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "floe: error on rank %d: %s\n", rank, e.what());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  PetscFinalize();
  MPI_Finalize();
  return code;
}
