// Contact of rigid bodies (Eqs. 17-20 reaching a rigid body as one rigid
// motion): a rigid body thrown at a wall, the floor, an obstacle or another
// rigid body stays on a rigid motion of its rest shape in every step, keeps
// its volume, and one seeded flush against a wall stays where it was put.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "driver/invariants.hpp"
#include "driver/run.hpp"
#include "helpers.hpp"
#include "setup/make_simulation.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// How far body b's particles are from the best rigid motion of its rest
/// shape (Kabsch, over all ranks), and the volume of their bounding box.
struct RigidFit {
  double rms = 0;     // m, RMS distance from the best rigid motion
  double volume = 0;  // m^3, of the axis-aligned bounding box of the particles
  Vector3d com = Vector3d::Zero();
};

RigidFit rigid_fit(floe::Simulation& sim, int b) {
  floe::HostParticles hp = floe::to_host(sim.particles);
  // n, sum x, sum |x|^2, sum q, sum |q|^2, sum x q^T: one reduction.
  double s[18] = {}, g[18];
  for (size_t p = 0; p < hp.x.size(); ++p) {
    if (hp.body[p] != b) continue;
    Vector3d x(hp.x[p].x, hp.x[p].y, hp.x[p].z), q(hp.rest[p].x, hp.rest[p].y, hp.rest[p].z);
    s[0] += 1;
    for (int a = 0; a < 3; ++a) s[1 + a] += x(a), s[5 + a] += q(a);
    s[4] += x.squaredNorm(), s[8] += q.squaredNorm();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) s[9 + 3 * r + c] += x(r) * q(c);
  }
  MPI_Allreduce(s, g, 18, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  double n = g[0];
  Vector3d mx(g[1] / n, g[2] / n, g[3] / n), sq(g[5], g[6], g[7]);
  Matrix3d H;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) H(r, c) = g[9 + 3 * r + c] - mx(r) * sq(c);
  Eigen::JacobiSVD<Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3d D = Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
  // sum |x - mx - R q|^2 = sum |x - mx|^2 + sum |q|^2 - 2 tr(R^T H) (q sums to 0)
  double e2 = g[4] - n * mx.squaredNorm() + g[8] - 2 * (R.transpose() * H).trace();
  // The bounding box in the body's own frame (R^T (x - mx)): a turning body
  // keeps its volume there.
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {1e300, 1e300, 1e300}, glo[3], ghi[3];
  for (size_t p = 0; p < hp.x.size(); ++p) {
    if (hp.body[p] != b) continue;
    Vector3d y = R.transpose() * (Vector3d(hp.x[p].x, hp.x[p].y, hp.x[p].z) - mx);
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], y(a)), hi[a] = std::min(hi[a], -y(a));
  }
  MPI_Allreduce(lo, glo, 3, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(hi, ghi, 3, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  RigidFit f;
  f.rms = std::sqrt(std::max(e2, 0.0) / n);
  f.volume = 1;
  for (int a = 0; a < 3; ++a) f.volume *= -ghi[a] - glo[a];
  f.com = mx;
  return f;
}

/// A 10-cell rigid cube (h = 1/32) in a 32 x 16 x 16 box without liquid,
/// thrown at what `target` names.
std::string thrown_cube(const std::string& target, double speed) {
  std::string v = std::to_string(speed);
  std::string obstacle, other, velocity = "[" + v + ", 0, 0]", gravity = "[0, 0, 0]";
  if (target == "floor") velocity = "[0, -" + v + ", 0]", gravity = "[0, -9.81, 0]";
  if (target == "obstacle") obstacle = "obstacles: [{shape: box, min: [0.78125, 0, 0], max: [1, 0.5, 0.5]}]\n";
  if (target == "body")
    other = "  - {shape: box, material: steel, min: [0.625, 0.09375, 0.09375], "
            "max: [0.9375, 0.40625, 0.40625]}\n";
  double x0 = target == "body" ? 0.15625 : 0.4375;
  double y0 = target == "floor" ? 0.125 : 0.09375;
  auto num = [](double d) { return std::to_string(d); };
  return "domain: {size: [1, 0.5, 0.5], cell_size: 0.03125}\n"
         "gravity: " + gravity + "\n"
         "materials:\n"
         "  steel: {density: 2000, mode: rigid, alpha: 1.0, bounce: 0.5}\n"
         "bodies:\n"
         "  - {shape: box, material: steel, min: [" + num(x0) + ", " + num(y0) + ", 0.09375], "
         "max: [" + num(x0 + 0.3125) + ", " + num(y0 + 0.3125) + ", 0.40625], velocity: " +
         velocity + "}\n" + other + obstacle +
         "time: {frames: 1, fps: 8, cfl: 1.0}\n"
         "flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}\n";
}

struct Contact {
  double worst_rms = 0, worst_volume = 0;
  double closest = 1e300;  // m, of the two bodies' centres along x
};

Contact run_contact(const std::string& yaml, int steps) {
  floe::Scene s = floe::test::scene_from(yaml);
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  const double edge = 0.3125;
  double v0 = rigid_fit(sim, 0).volume;
  Contact c;
  floe::RunOptions opt = floe::test::unwritten(steps);
  opt.after_step = [&](floe::Simulation& sm) {
    std::vector<RigidFit> fits;
    for (size_t b = 0; b < sm.bodies.size(); ++b) {
      RigidFit f = rigid_fit(sm, int(b));
      fits.push_back(f);
      c.worst_rms = std::max(c.worst_rms, f.rms / edge);
      c.worst_volume = std::max(c.worst_volume, std::fabs(f.volume / v0 - 1));
      if (floe::test::world_rank() == 0 && getenv("FLOE_CONTACT_TRACE"))
        std::printf("step %lld body %zu rms %.4f %% vol %.4f %% com %.4f %.4f %.4f\n",
                    (long long)sm.step, b, 100 * f.rms / edge, 100 * (f.volume / v0 - 1),
                    f.com(0), f.com(1), f.com(2));
    }
    if (fits.size() == 2) c.closest = std::min(c.closest, fits[1].com(0) - fits[0].com(0));
  };
  floe::run(sim, opt);
  return c;
}

}  // namespace

TEST(Contact, RigidCubeStaysRigidAgainstWallFloorObstacleAndBody) {
  FLOE_REQUIRE_BACKEND();
  for (const char* target : {"wall", "floor", "obstacle", "body"})
    for (double speed : {1.0, 5.0, 10.0}) {
      Contact c = run_contact(thrown_cube(target, speed), 30);
      EXPECT_LT(c.worst_rms, 0.005) << target << " at " << speed << " m/s: RMS / edge";
      EXPECT_LT(c.worst_volume, 0.01) << target << " at " << speed << " m/s: box volume";
      // Cubes side by side touch at one edge apart; a tenth of a cell of overlap at most.
      if (std::string(target) == "body")
        EXPECT_GT(c.closest, 0.3125 - 0.1 * 0.03125) << speed << " m/s: the cubes overlap";
    }
}

TEST(Contact, ABodyPlacedAgainstTheWallsStaysWhereItWasPut) {
  FLOE_REQUIRE_BACKEND();
  // Flush against the walls x = 0, y = 0 and z = 0: with nothing pushing it,
  // and resting in the corner under gravity, it stays to 1 % of h for 2 s
  // (28 and 69 steps). Under gravity the pressure solve sees the body as a liquid
  // column spreading from the corner: the walls' pushes would slide it off
  // them and the spreading would turn it and lift it by its corners (0.30 h
  // in 20 steps once); hold_against_walls keeps of each wall's push what stops
  // motion into the wall, and the floor's push holds it against turning.
  for (const char* gravity : {"[0, 0, 0]", "[0, -9.81, 0]"}) {
    floe::Scene s = floe::test::scene_from(std::string(R"(
domain: {size: [1, 0.5, 0.5], cell_size: 0.03125}
gravity: )") + gravity + R"(
materials:
  steel: {density: 2000, mode: rigid, alpha: 1.0, bounce: 0.5}
bodies: [{shape: box, material: steel, min: [0, 0, 0], max: [0.3125, 0.3125, 0.3125]}]
time: {frames: 20, fps: 10, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
)");
    floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
    Vector3d start = rigid_fit(sim, 0).com;
    double worst = 0;
    floe::RunOptions opt = floe::test::unwritten();
    int steps = 0;
    opt.after_step = [&](floe::Simulation& sm) {
      worst = std::max(worst, (rigid_fit(sm, 0).com - start).norm());
      ++steps;
    };
    floe::run(sim, opt);
    EXPECT_GE(steps, 20) << "gravity " << gravity << ": steps in the 2 s";
    EXPECT_LT(worst, 0.01 * s.h) << "gravity " << gravity << ": moved from where it was put, m";
  }
}

TEST(Contact, ARigidBodyBouncesOffAWallAsItsBounceSays) {
  FLOE_REQUIRE_BACKEND();
  // A rigid cube at 1 m/s into the wall x = 1 in zero gravity, nothing else in
  // the box: it comes back at gamma times its speed (Eq. 18 on the body as a
  // whole). Measured from its centre after the bounce.
  for (double gamma : {0.0, 0.5, 1.0}) {
    floe::Scene s = floe::test::scene_from(R"(
domain: {size: [1, 0.5, 0.5], cell_size: 0.03125}
gravity: [0, 0, 0]
materials: {steel: {density: 2000, mode: rigid, alpha: 1.0, bounce: )" + std::to_string(gamma) + R"(}}
bodies: [{shape: box, material: steel, min: [0.4, 0.15, 0.15], max: [0.6, 0.35, 0.35], velocity: [1, 0, 0]}]
time: {frames: 20, fps: 30}
)");
    floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
    floe::RunOptions opt = floe::test::unwritten();
    std::vector<std::pair<double, double>> track;  // time, centre x
    opt.after_step = [&](floe::Simulation& sm) { track.push_back({sm.time, rigid_fit(sm, 0).com(0)}); };
    floe::run(sim, opt);
    // It meets the wall at 0.39 s; from 0.45 s it has left it.
    size_t a = 0, b = track.size() - 1;
    while (a < b && track[a].first < 0.45) ++a;
    double v = (track[b].second - track[a].second) / (track[b].first - track[a].first);
    EXPECT_LT(v, 0.01) << "gamma " << gamma << ": still moving into the wall";
    // The liquid solve the body takes part in held it back as it left the wall
    // (0.85 of a full bounce) until a body could part from a wall (0.95 now).
    EXPECT_NEAR(-v, gamma, 0.1 * gamma + 0.03) << "gamma " << gamma << ": rebound speed, m/s";
  }
}

TEST(Contact, ARigidBodyLeavesAWallAtItsOwnSpeed) {
  FLOE_REQUIRE_BACKEND();
  // A block half a cell from the wall x = 0, moving away from it at 0.2 m/s in
  // zero gravity: nothing acts on it. The projection sees the body as liquid;
  // a wall that held the liquid to it (u . n = 0 on its faces while the body's
  // cell empties) pulled 5 % of the speed back in the first step.
  floe::Scene s = floe::test::scene_from(R"(
domain: {size: [0.6, 0.2, 0.2], cell_size: 0.0125}
gravity: [0, 0, 0]
materials: {wood: {density: 500, mode: rigid, alpha: 1.0}}
bodies: [{shape: box, material: wood, min: [0.00625, 0.05, 0.05], max: [0.10625, 0.15, 0.15], velocity: [0.2, 0, 0]}]
time: {frames: 5, fps: 20}
)");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  std::vector<double> x;  // the centre's x after each step
  floe::RunOptions opt = floe::test::unwritten();
  opt.after_step = [&](floe::Simulation& sm) { x.push_back(rigid_fit(sm, 0).com(0)); };
  floe::run(sim, opt);
  ASSERT_GE(x.size(), 2u);
  double v = (x.back() - 0.05625) / sim.time;  // from where it was put
  EXPECT_NEAR(v, 0.2, 0.2 * 0.01) << "its mean speed, m/s (0.190 held to the wall)";
}
