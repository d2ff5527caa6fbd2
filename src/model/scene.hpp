// The scene: everything a run is made of, as setup/scene_file.hpp reads it from
// one human-written YAML file, each value checked where it is read.
#pragma once
#include <cmath>
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "backend/exec.hpp"

namespace floe {

using Vec3 = std::array<double, 3>;

/// \brief A scene error: file, line (1-based, 0 when unknown) and key path.
class SceneError : public std::runtime_error {
 public:
  SceneError(const std::string& file, int line, const std::string& key, const std::string& msg);
  std::string file, key;
  int line;
};

enum class MatchMode { rigid = 0, linear = 1, quadratic = 2 };

/// \brief How a body is held together: the paper's shape matching coupled into
/// FLIP (Eqs. 15-16), or one of the two it is compared with in Table 2.
enum class Constraint {
  shape_matching = 0,  // x* = x + alpha (g - x), u* = (u + (x* - x0)/dt) / 2
  macklin = 1,         // Macklin et al. 2014: rigid goals, u* = (x* - x0)/dt
  rigid_fluid = 2,     // Carlson et al. 2004: velocities projected to a rigid motion
};

/// \brief A material; it is a solid when `solid` is set, and its particles are
/// then held in shape by shape matching (Sec. 3.3, Sec. 4).
struct Material {
  std::string name;
  double density = 1000.0;  // kg/m^3
  bool solid = false;
  MatchMode mode = MatchMode::rigid;
  Constraint constraint = Constraint::shape_matching;
  double alpha = 1.0;        // stiffness, Eq. 15
  double beta = 0.0;         // elasticity, Eq. 14
  double damping = 0.0;      // tangential damping d at the virtual boundary (Sec. 5.1)
  double bounce = 0.5;       // gamma of Eq. 18
  double shrink = 0.3;       // lambda of Eq. 17
  double buoyancy = 0.0;     // upward force per particle, as a fraction of gravity (Sec. 7.2.3)
  double diffusivity = 0.0;  // thermal diffusivity b of Eq. 21, m^2/s
  bool melts = false;        // a solid with a melting point (Sec. 5.3)
  double melting_point = 0;  // temperature at which a solid particle turns fluid
  int melts_into = -1;       // the fluid material it becomes
  // Sec. 6: an immiscible liquid is a fluid held by a sparse shape-matching
  // constraint (alpha 0.05, beta 0.8, linear) with the release rule of Alg. 2.
  bool immiscible = false;
  double release_distance = 2.0;      // c of Alg. 2, in [1, 3]
  bool conservative_release = false;  // released particles keep place and velocity
  bool air = false;                   // the air phase of MultiFLIP (scene key `air`)
  /// \brief Held together by shape matching: a solid or an immiscible liquid.
  bool matched() const { return solid || immiscible; }
};

enum class ShapeKind { box, sphere, cylinder, mesh };

struct TriangleMesh;

/// \brief A region of space: box (lo, hi), sphere (center, radius), cylinder
/// (center of its axis, radius, height along `axis`), or a closed triangle mesh
/// (its bounding box centred at `center`, its largest side `height` long).
struct Shape {
  ShapeKind kind = ShapeKind::box;
  Vec3 lo{}, hi{};
  Vec3 center{};
  double radius = 0, height = 0;
  double inner_radius = 0;  // a cylinder with inner_radius > 0 is a tube
  int axis = 1;
  std::shared_ptr<const TriangleMesh> mesh;
  bool contains(const Vec3& p) const;
  /// The box's middle, or the centre of a sphere, cylinder or mesh.
  Vec3 middle() const;
};

/// \brief Where a moving obstacle is at a time: x -> R (x - pivot) + pivot + offset,
/// on the host and in kernels alike.
struct Pose {
  double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major
  double pivot[3] = {0, 0, 0}, offset[3] = {0, 0, 0};
  FLOE_HD void apply(const double x[3], double out[3]) const {
    double d[3] = {x[0] - pivot[0], x[1] - pivot[1], x[2] - pivot[2]};
    for (int r = 0; r < 3; ++r)
      out[r] = R[3 * r] * d[0] + R[3 * r + 1] * d[1] + R[3 * r + 2] * d[2] + pivot[r] + offset[r];
  }
  /// The point that apply takes to x (R^T: R is a rotation).
  FLOE_HD void undo(const double x[3], double out[3]) const {
    double d[3] = {x[0] - pivot[0] - offset[0], x[1] - pivot[1] - offset[1],
                   x[2] - pivot[2] - offset[2]};
    for (int r = 0; r < 3; ++r) out[r] = R[r] * d[0] + R[3 + r] * d[1] + R[6 + r] * d[2] + pivot[r];
  }
  Vec3 apply(const Vec3& x) const {
    Vec3 out;
    apply(x.data(), out.data());
    return out;
  }
  Vec3 undo(const Vec3& x) const {
    Vec3 out;
    undo(x.data(), out.data());
    return out;
  }
};

/// \brief A mesh obstacle's motion (its `motion` key): none, a constant
/// velocity, a spin about a pivot, an oscillation offset = amplitude
/// sin(2 pi t / period), or keyframes (offset linear, rotation slerped about
/// the mesh's centre, held before the first and after the last).
struct Motion {
  enum class Kind { none, velocity, spin, oscillate, keyframes } kind = Kind::none;
  Vec3 velocity{}, spin{}, pivot{}, amplitude{};
  double period = 1;
  struct Key {
    double time = 0;
    Vec3 offset{}, rotation{};  // rotation: about x, then y, then z, degrees
  };
  std::vector<Key> keys;
  Vec3 centre{};  // the keyframes' centre of rotation (the mesh's `center`)
  Pose at(double t) const;
};

/// \brief An obstacle of shape mesh (closed), placed, and how it moves.
struct Collider {
  Shape shape;
  Motion motion;
  bool moves() const { return motion.kind != Motion::Kind::none; }
};

/// \brief Particles seeded inside a shape, of one material, with a velocity
/// and a temperature.
struct FluidBlock {
  Shape shape;
  int material = 0;
  Vec3 velocity{};
  Vec3 spin{};  // angular velocity [rad/s] about the shape's centre, added to velocity
  double temperature = 0;
};

/// \brief One body: particles seeded in a shape, held together by shape matching.
struct BodySpec {
  Shape shape;
  int material = 0;
  Vec3 velocity{};
  Vec3 spin{};  // angular velocity [rad/s] about the shape's centre, added to velocity
  double temperature = 0;
  bool clamped = false;  // particles whose rest position is in clamp stay there
  Vec3 clamp_lo{}, clamp_hi{};
};

/// \brief Liquid let into the domain (sources:): `rate` m^3/s seeded in the
/// shape's cells, or with no rate the shape kept full (its cells refilled to
/// particles_per_cell every step); the free liquid in its cells moves at
/// `velocity`, from `start` to `end` (s).
struct SourceSpec {
  Shape shape;
  int material = 0;
  Vec3 velocity{};
  double rate = 0;  // m^3/s; 0: kept full
  double start = 0, end = 1e300;
  double temperature = 0;
  bool active(double t) const { return t >= start && t < end; }
};

struct SolverSettings {
  std::string solver = "mgpcg";  // mgpcg (floe's own) | gamg | hypre | jacobi (PETSc)
  double rtol = 1e-6;
  int max_iterations = 500;
  // mgpcg across ranks: the first coarse level of at most this many cells (all
  // ranks') is gathered onto every rank. Larger: fewer rounds a cycle, more
  // work done alike on every rank and a larger allgather.
  int gather_cells = 8192;
};

/// \brief A region held at a fixed temperature (a hot wall, a heater).
struct HeatSource {
  Shape shape;
  double temperature = 0;
};

/// \brief Heat transfer (Eq. 21): on when a material diffuses heat or melts.
struct HeatSettings {
  bool on = false;
  std::vector<HeatSource> sources;
  SolverSettings solver{"jacobi", 1e-8, 1000};
};

struct TimeSettings {
  int frames = 1;
  double fps = 30;
  double cfl = 1.0;
  double max_dt = 0;    // 0: one frame
  double fixed_dt = 0;  // > 0: use this dt (checked against the CFL limit)
  // The share of its cells' volume a rate source may let in a step (choose_dt;
  // chosen by measurement, runs/bench/NOTES.md 2026-12-23: the inflow case).
  double source_share = 0.05;
};

// flip: Eq. 3's blend of FLIP and PIC; apic: the affine particle-in-cell transfer
// (Jiang et al. 2015), each particle carrying its velocity's gradient; automatic
// (`auto`, the default): APIC in a scene with bodies (a body alone keeps its
// spin, a thrown one its momentum), FLIP in one without, whose liquid APIC lets
// bunch (runs/bench/NOTES.md 2026-12-24: the default scene's filled volume
// strays 1.8 % from its first value with APIC, 0.9 % with FLIP, the density
// projection on; APIC for the bodies' particles alone beside a FLIP liquid
// lost 19 % of a thrown sphere's momentum in 0.2 s).
enum class Transfer { flip, apic, automatic };

// How the free liquid's particles move (g2p_advect). rk2: RK2 through the grid
// velocity. euler: x + dt u by the new velocity g2p read (APIC: the particle's
// own; FLIP: the grid's at the particle, without FLIP's noise), after the
// pressure's push: symplectic Euler, so a liquid turning alone keeps x x u,
// where RK2's midpoint bends each path by (w dt)^2 / 2 that nothing turns the
// velocity by (12 % of a turning ball's spin in a turn at 64 cells). automatic
// (`auto`, the default): euler, but rk2 within about a cell of a wall, a box
// or a mesh (near_solid), where the wall's push turns the flow and RK2 follows
// the curved path along it (moved straight there too, the liquid crossed a gap
// a mesh narrows 3.6 % too fast at 16 cells with APIC, 4.5 % with FLIP by its
// own velocity, against 0.0 %). The quasi-2-D cases of docs/validation.md
// (sloshing, Ritter, Torricelli: 2 cells between walls) move by RK2 all
// through. FLIP moved by its own velocity instead: the default scene's filled
// volume strayed 1.12 % from its first value against 0.95 %. Without the
// density projection the straight move lets a splash's filled volume drift
// more than RK2 (6.6 % against 2.0 % in the default scene's first second),
// which the projection takes back (runs/bench/NOTES.md, 2026-12-25).
enum class Move { rk2, euler, automatic };

struct FlipSettings {
  Transfer transfer = Transfer::automatic;
  Move move = Move::automatic;
  double ratio = 0.95;  // a in Eq. 3 (flip)
  int particles_per_cell = 8;
  double jitter = 1.0;  // fraction of the sub-cell a particle may move
  unsigned seed = 1;
  // Share of each liquid cell's deviation from rest density undone per step by
  // moving the particles (Kugelstadt et al. 2021; project_density); 0: off.
  // 0.75 measured best of 0.25-1 (runs/bench/NOTES.md, 2026-12-22): the
  // floating block within 2 % of Archimedes at 24 and 32 cells, and the coarse
  // dam break's front 16 % fast where 1 made it 33 % (FLIP alone 20 %).
  double density_projection = 0.75;
  // The change of the last step's pressure push along each free liquid
  // particle's move added to its velocity (predict_pressure): a second-order
  // split for the particles RK2 moves (flip.move; one-phase runs only). A
  // particle moved straight took the push where it was, as symplectic Euler
  // does, and is left alone. Off by default, measured (runs/bench/NOTES.md,
  // 2026-12-25, with the straight move): closer to theory in Torricelli and
  // the open drain, but Ritter's front at 8 and 16 cells 0.8 / 2.3 -> 1.6 /
  // 3.7 % and the finer wavemaker 3.6 -> 4.3 %, and its push's round sends a
  // tenth more a step (2.775 MB against 2.534 on the 64^3 dam break's
  // 1 x 1 x 2, 2026-12-24).
  bool predict_pressure = false;
  // FLIP's increment beside the surface taken as the increment extrapolated
  // (extrapolate_velocity: the base grows from the faces the projection set;
  // one-phase FLIP): a turning ball no longer loses spin at every step
  // whatever dt (8 steps at a sixteenth of the CFL number: 0.9998 of L kept
  // against 0.978). On by default, measured with the move by the particle's
  // own velocity (runs/bench/NOTES.md, 2026-12-25): the turning ball 7.4 ->
  // 3.4 % at 64 cells, Ritter's front closer at every grid, Torricelli's jet
  // at 320 cells 1.2 -> 2.5 % further (at 80 / 160 cells 16.1 / 4.3 -> 17.6 /
  // 4.9 % slow, seeds 1-4's mean, 2026-12-25), the sloshing wave at 32 cells
  // -0.07 -> -0.14 % (40 seeds); each rank grows u_old over its ghost faces
  // too (it is not sent).
  bool consistent_increment = true;
};

struct OutputSettings {
  std::string directory = "out";
  int every = 1;                   // write every N frames
  int checkpoint_every = 0;        // a checkpoint every N frames (0: none by frame count)
  double checkpoint_minutes = 30;  // and one every T minutes of wall time (0: none)
  int checkpoint_keep = 2;         // the newest K checkpoints are kept
  /// Grid fields written into every frame beside the particles (output.fields):
  /// any of pressure, velocity, fraction, temperature.
  std::vector<std::string> fields;
  /// Frames written by a thread of their own while the next steps run
  /// (output.background): for nodes whose host cores idle during the step (a GPU
  /// per rank); where the ranks' threads fill the cores, the writer's MPI
  /// competes with them (runs/bench/NOTES.md, 2026-12-17).
  bool background = false;
};

/// \brief A sensor sampled every step into probes.csv (probes:): one point, or
/// `count` points evenly from `from` to `to` (a line), each read in the cell
/// that holds it.
struct ProbeSpec {
  std::string name;
  Vec3 from{0, 0, 0}, to{0, 0, 0};
  int count = 1;
};

struct Scene {
  std::string file;  // where it came from, for messages
  Vec3 size{1, 1, 1};
  std::array<int, 3> cells{32, 32, 32};
  double h = 1.0 / 32;
  Vec3 gravity{0, -9.81, 0};
  std::vector<Material> materials;
  std::vector<FluidBlock> fluids;
  std::vector<BodySpec> bodies;  // solids and blocks of immiscible liquid
  int air = -1;                  // the air material, when the scene has an air phase
  std::vector<Shape> bubbles;    // air seeded here even inside fluid blocks
  std::vector<Shape> obstacles;  // static boxes
  std::vector<Collider> colliders;  // closed meshes (obstacles of shape mesh), static or moving
  std::vector<SourceSpec> sources;
  std::vector<Shape> sinks;  // the liquid's particles that enter one are removed
  // domain.open: open[2 a + s] for the face at the low (s 0) or high (s 1)
  // end of axis a: pressure 0 past it, and what crosses it leaves the run.
  std::array<bool, 6> open{};
  TimeSettings time;
  FlipSettings flip;
  SolverSettings pressure;
  HeatSettings heat;
  OutputSettings output;
  std::vector<ProbeSpec> probes;
  std::array<int, 3> ranks{0, 0, 0};  // 0: chosen by rank_grid
  /// Where the cut planes between ranks go (domain.balance): by the work, at the
  /// start, before any step whose busiest rank would end it holding more than
  /// `above` times the mean particles, and at the end of every `every`-th frame
  /// (0: never); on another rank grid where domain.ranks leaves it open.
  struct Balance {
    bool start = true;
    int every = 0;
    double above = 1.15;
  } balance;
  int domain_line = 0, ranks_line = 0;  // where domain and domain.ranks are, for messages
  std::string text_hash;                // hex hash of the file text and overrides
  std::string text;                     // the file's text, then the overrides as --set lines

  int material_index(const std::string& name) const;
  bool any_open() const { return open[0] || open[1] || open[2] || open[3] || open[4] || open[5]; }
  /// Liquid leaves the run: through an open face or into a sink.
  bool drains() const { return any_open() || !sinks.empty(); }
  /// Whether the transfer is APIC (FlipSettings: auto takes it where there are bodies).
  bool affine() const {
    return flip.transfer == Transfer::apic ||
           (flip.transfer == Transfer::automatic && !bodies.empty());
  }
  bool obstacles_move() const {
    for (const Collider& c : colliders)
      if (c.moves()) return true;
    return false;
  }
  /// The (i, j, k) of global cell c = (k n_y + j) n_x + i.
  std::array<int, 3> cell_at(std::int64_t c) const {
    return {int(c % cells[0]), int(c / cells[0] % cells[1]),
            int(c / (std::int64_t(cells[0]) * cells[1]))};
  }
  /// The particles' mean spacing h / cbrt(particles_per_cell), m.
  double particle_spacing() const { return h / std::cbrt(double(flip.particles_per_cell)); }
};

}  // namespace floe
