// Shape matching (Eqs. 8-16): exact for rigid motions and quadratic
// deformations, finite for degenerate bodies, the same on any rank count.
#include <gtest/gtest.h>

#include <random>

#include "model/bodies.hpp"
#include "setup/make_simulation.hpp"
#include "setup/scene_file.hpp"
#include "stages/body_sums.hpp"
#include "driver/pipeline.hpp"
#include "driver/run.hpp"
#include "model/shape_math.hpp"
#include "stages/stages.hpp"
#include "helpers.hpp"
#include "kernels/shape_match_k.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// Rest sums and step sums of a point set, as the reductions would give them.
struct Cloud {
  std::vector<Vector3d> rest, now;
};

floe::Body make_body(const Cloud& c, floe::MatchMode mode, double beta) {
  floe::Body b;
  b.mode = mode;
  b.beta = beta;
  Vector3d com = Vector3d::Zero();
  for (const Vector3d& p : c.rest) com += p;
  com /= double(c.rest.size());
  std::vector<double> s(floe::kRestSums, 0.0);
  for (const Vector3d& p : c.rest) {
    Eigen::Matrix<double, 9, 1> t = floe::quadratic_terms(p - com);
    s[0] += 1;
    for (int i = 0; i < 9; ++i) s[1 + i] += t(i);
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 9; ++j) s[10 + 9 * i + j] += t(i) * t(j);
  }
  floe::set_rest(b, s.data());
  for (int a = 0; a < 3; ++a) b.rest_com[a] = com(a), b.com[a] = com(a) + 0.3;  // a stale reference
  return b;
}

/// The goals of every point after matching `now` against the rest shape.
std::vector<Vector3d> goals(floe::Body& b, const Cloud& c) {
  Vector3d rest_com(b.rest_com), ref(b.com);
  std::vector<double> s(floe::kBodySums, 0.0);
  for (size_t i = 0; i < c.rest.size(); ++i) {
    Eigen::Matrix<double, 9, 1> t = floe::quadratic_terms(c.rest[i] - rest_com);
    Vector3d d = c.now[i] - ref;
    s[0] += 1;
    for (int a = 0; a < 3; ++a) s[1 + a] += d(a);
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 9; ++k) s[4 + 9 * a + k] += d(a) * t(k);
  }
  floe::BodyGoal g = floe::match_body(b, s.data());
  Eigen::Map<Eigen::Matrix<double, 3, 9, Eigen::RowMajor>> C(g.C);
  std::vector<Vector3d> out;
  for (const Vector3d& p : c.rest)
    out.push_back(C * floe::quadratic_terms(p - rest_com) + Vector3d(g.c));
  return out;
}

double worst(const std::vector<Vector3d>& a, const std::vector<Vector3d>& b) {
  double w = 0;
  for (size_t i = 0; i < a.size(); ++i) w = std::max(w, (a[i] - b[i]).norm());
  return w;
}

Cloud random_block(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Cloud c;
  for (int i = 0; i < n; ++i) c.rest.push_back(Vector3d(u(rng), 0.5 * u(rng), 0.25 * u(rng)));
  return c;
}

}  // namespace

TEST(ShapeMatching, RigidMotionIsMatchedExactly) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    Cloud c = random_block(60, seed);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-3, 3);
    Matrix3d R =
        Eigen::AngleAxisd(u(rng), Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    Vector3d t(u(rng), u(rng), u(rng));
    for (const Vector3d& p : c.rest) c.now.push_back(R * p + t);
    for (floe::MatchMode m :
         {floe::MatchMode::rigid, floe::MatchMode::linear, floe::MatchMode::quadratic}) {
      floe::Body b = make_body(c, m, 0.7);
      EXPECT_LT(worst(goals(b, c), c.now), 1e-9) << "seed " << seed << " mode " << int(m);
      EXPECT_LT((Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(b.rotation) - R).norm(),
                1e-9);
    }
  }
}

TEST(ShapeMatching, QuadraticModeReproducesAQuadraticDeformation) {
  Cloud c = random_block(200, 7);
  Eigen::Matrix<double, 3, 9> Q;
  Q << 1.1, 0.1, 0.0, 0.3, 0.0, 0.1, 0.2, 0.0, 0.0,  //
      0.0, 0.9, 0.2, 0.0, -0.2, 0.0, 0.0, 0.1, 0.0,  //
      0.1, 0.0, 1.0, 0.0, 0.0, 0.4, 0.0, 0.0, -0.3;
  Vector3d com = Vector3d::Zero();
  for (const Vector3d& p : c.rest) com += p;
  com /= double(c.rest.size());
  for (const Vector3d& p : c.rest)
    c.now.push_back(Q * floe::quadratic_terms(p - com) + Vector3d(2, 1, 0));
  floe::Body quad = make_body(c, floe::MatchMode::quadratic, 1.0);
  EXPECT_LT(worst(goals(quad, c), c.now), 1e-8);
  // The rigid fit cannot follow it: the test would catch a mode that did nothing.
  floe::Body rigid = make_body(c, floe::MatchMode::rigid, 1.0);
  EXPECT_GT(worst(goals(rigid, c), c.now), 1e-2);
}

TEST(ShapeMatching, DegenerateBodiesGiveFiniteGoals) {
  std::vector<Cloud> cases(4);
  cases[0].rest = {Vector3d(0.2, 0.3, 0.4)};                                     // one particle
  for (int i = 0; i < 8; ++i) cases[1].rest.push_back(Vector3d(0.1 * i, 0, 0));  // collinear
  for (int i = 0; i < 16; ++i)
    cases[2].rest.push_back(Vector3d(0.1 * (i % 4), 0.1 * (i / 4), 0));  // planar
  for (int i = 0; i < 8; ++i)
    cases[3].rest.push_back(1e-4 * Vector3d(i & 1, (i >> 1) & 1, i >> 2));  // tiny quadratic
  Matrix3d R = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (size_t k = 0; k < cases.size(); ++k) {
    Cloud& c = cases[k];
    for (const Vector3d& p : c.rest) c.now.push_back(R * p + Vector3d(0.5, 0, 0));
    for (floe::MatchMode m :
         {floe::MatchMode::rigid, floe::MatchMode::linear, floe::MatchMode::quadratic}) {
      floe::Body b = make_body(c, m, 0.5);
      std::vector<Vector3d> g = goals(b, c);
      for (const Vector3d& x : g) ASSERT_TRUE(x.allFinite()) << "case " << k << " mode " << int(m);
      // A rigid motion of a degenerate body is still matched.
      EXPECT_LT(worst(g, c.now), 1e-6) << "case " << k << " mode " << int(m);
    }
  }
}

TEST(ShapeMatching, BodySumsOnAnyRankCountEqualTheSerialSums) {
  FLOE_REQUIRE_BACKEND();
  // A body across the middle of the domain, where the rank boundary falls.
  floe::Scene s = floe::test::scene_from(R"(
domain: {size: [1, 0.5, 0.5], cell_size: 0.0625}
materials: {water: {density: 1000}, rubber: {density: 900, mode: quadratic, beta: 0.5}}
fluids: [{shape: box, material: water, min: [0, 0, 0], max: [1, 0.125, 0.5]}]
bodies: [{shape: sphere, material: rubber, center: [0.5, 0.25, 0.25], radius: 0.15}]
time: {frames: 1, fps: 30}
)");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  std::vector<double> sums = floe::body_step_sums(sim);
  // The same sums from every particle, gathered to each rank and added serially.
  floe::HostParticles hp = floe::to_host(sim.particles);
  std::vector<double> mine(floe::kBodySums, 0.0), all(floe::kBodySums);
  double m = floe::particle_mass(s, 1);
  const floe::Body& b = sim.bodies[0];
  for (size_t p = 0; p < hp.x.size(); ++p) {
    if (hp.body[p] != 0) continue;
    Eigen::Matrix<double, 9, 1> t =
        floe::quadratic_terms(Vector3d(hp.rest[p].x, hp.rest[p].y, hp.rest[p].z));
    double d[3] = {hp.x[p].x - b.com[0], hp.x[p].y - b.com[1], hp.x[p].z - b.com[2]};
    mine[0] += m;
    for (int a = 0; a < 3; ++a) mine[1 + a] += m * d[a];
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 9; ++k) mine[4 + 9 * a + k] += m * d[a] * t(k);
  }
  MPI_Allreduce(mine.data(), all.data(), floe::kBodySums, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  for (int k = 0; k < floe::kBodySums; ++k)
    EXPECT_NEAR(sums[k], all[k], 1e-12 * std::abs(all[0]) + 1e-14) << "sum " << k;
  EXPECT_GT(b.members, 100);
  // Every rank built the same rest data.
  double com[3], lo[3], hi[3];
  for (int a = 0; a < 3; ++a) com[a] = b.rest_com[a];
  MPI_Allreduce(com, lo, 3, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(com, hi, 3, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(lo[a], hi[a]);
  EXPECT_NEAR(b.rest_com[0], 0.5, 0.01);
}

TEST(ShapeMatching, DryRunListsSolidStagesOnlyForSolidScenes) {
  floe::Scene fluid = floe::test::scene_from(floe::test::dam_break_yaml(16, 8, 8));
  floe::Scene solid =
      floe::load_scene(floe::test::source_dir() + "/runs/validation/floating_block.yaml");
  auto names = [](const floe::Scene& s) {
    std::string all;
    for (const floe::Stage& st : floe::build_pipeline(s, 1)) all += std::string(st.name) + " ";
    return all;
  };
  EXPECT_EQ(names(fluid).find("shape_match"), std::string::npos);
  EXPECT_EQ(names(fluid).find("penetration"), std::string::npos);
  EXPECT_NE(names(solid).find("shape_match"), std::string::npos);
  EXPECT_NE(names(solid).find("virtual_boundary"), std::string::npos);
  EXPECT_NE(names(solid).find("prevent_penetration"), std::string::npos);
}

TEST(ShapeMatching, RigidFluidRecoversTheRigidMotionOfItsParticles) {
  // Particles moving as V + w x r: the momentum sums must give back V and w.
  Cloud c = random_block(50, 3);
  Vector3d V(0.3, -1.2, 0.5), w(0.4, 2.0, -0.7), com = Vector3d::Zero();
  for (const Vector3d& p : c.rest) com += p;
  com /= double(c.rest.size());
  std::vector<double> s(floe::kMomentumSums, 0.0);
  for (const Vector3d& p : c.rest) {
    Vector3d r = p - com, u = V + w.cross(r), L = r.cross(u);
    s[0] += 1;
    for (int a = 0; a < 3; ++a) s[1 + a] += u(a), s[4 + a] += L(a);
    Matrix3d I = r.squaredNorm() * Matrix3d::Identity() - r * r.transpose();
    for (int i = 0; i < 9; ++i) s[7 + i] += I(i / 3, i % 3);
  }
  floe::Body b;
  for (int a = 0; a < 3; ++a) b.com[a] = com(a);
  double v_out[3], w_out[3];
  floe::BodyGoal g = floe::rigid_fluid_step(b, s.data(), 0.01, v_out, w_out);
  EXPECT_LT((Vector3d(v_out[0], v_out[1], v_out[2]) - V).norm(), 1e-12);
  EXPECT_LT((Vector3d(w_out[0], w_out[1], w_out[2]) - w).norm(), 1e-10);
  EXPECT_LT((Vector3d(g.c[0], g.c[1], g.c[2]) - (com + 0.01 * V)).norm(), 1e-12);
}

TEST(ShapeMatching, EveryConstraintKeepsARigidBodyRigid) {
  FLOE_REQUIRE_BACKEND();
  for (const char* c : {"shape_matching", "macklin", "rigid_fluid"}) {
    floe::Scene s = floe::test::scene_from(R"(
domain: {size: [0.5, 0.5, 0.5], cell_size: 0.0625}
materials:
  water: {density: 1000}
  wood: {density: 700, mode: rigid}
fluids: [{shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.15, 0.5]}]
bodies: [{shape: box, material: wood, min: [0.15, 0.25, 0.15], max: [0.35, 0.4, 0.35], velocity: [0.3, -1, 0]}]
time: {frames: 1, fps: 10}
)",
                                           {std::string("materials.wood.constraint=") + c});
    floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
    floe::RunOptions opt = floe::test::unwritten(15);
    floe::run(sim, opt);
    // RMS distance of the body particles from the best rigid motion of the rest shape.
    floe::HostParticles hp = floe::to_host(sim.particles);
    const floe::Body& b = sim.bodies[0];
    Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(b.rotation);
    double local[2] = {0, 0}, global[2];
    for (size_t p = 0; p < hp.x.size(); ++p) {
      if (hp.body[p] != 0) continue;
      Vector3d q(hp.rest[p].x, hp.rest[p].y, hp.rest[p].z), x(hp.x[p].x, hp.x[p].y, hp.x[p].z);
      local[0] += (x - (R * q + Vector3d(b.com))).squaredNorm();
      local[1] += 1;
    }
    MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    double rms = std::sqrt(global[0] / global[1]);
    EXPECT_LT(rms, 1e-3 * 0.2) << c << ": RMS deviation from a rigid motion, m";
    EXPECT_GT(sim.bodies[0].com[1], 0.0) << c;
  }
}

// The point functions of kernels/shape_match_k.hpp against hand-worked cases.
namespace {

floe::BodyGoalRow turned_row() {
  // C = [R 0 0] with R a quarter turn about z, plus a stretch of 2 q_x^2 into
  // x (the q_x^2 column of the quadratic part); centre (1, 2, 3).
  floe::BodyGoalRow t;
  double R[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) t.C[9 * r + c] = R[3 * r + c];
  t.C[3] = 2;  // row x, column q_x^2
  t.c = floe::Vec3d(1, 2, 3);
  return t;
}

}  // namespace

TEST(ShapeMatchKernels, Eq13GoalIsCTimesQuadraticTermsPlusTheCentre) {
  floe::BodyGoalRow t = turned_row();
  // q = (0.5, 0.25, -1): R q = (-0.25, 0.5, -1), 2 q_x^2 = 0.5 on x.
  floe::Vec3d g = floe::goal_position(t, floe::Vec3d(0.5, 0.25, -1));
  EXPECT_DOUBLE_EQ(g.x, 1 - 0.25 + 0.5);
  EXPECT_DOUBLE_EQ(g.y, 2 + 0.5);
  EXPECT_DOUBLE_EQ(g.z, 3 - 1);
}

TEST(ShapeMatchKernels, Eq15MovesTheShareAlphaOfTheWay) {
  floe::Vec3d x(0, 0, 0), g(1, -2, 4);
  floe::Vec3d h = floe::toward_goal(x, g, 0.25);
  EXPECT_DOUBLE_EQ(h.x, 0.25);
  EXPECT_DOUBLE_EQ(h.y, -0.5);
  EXPECT_DOUBLE_EQ(h.z, 1.0);
  floe::Vec3d full = floe::toward_goal(x, g, 1.0);
  EXPECT_DOUBLE_EQ(full.y, -2.0);
}

TEST(ShapeMatchKernels, Eq16VelocityRules) {
  floe::BodyGoalRow t = turned_row();
  floe::Vec3d xs(1.1, 2.0, 3.0), x0(1.0, 2.0, 3.2), v(3, 0, 0);
  double dt = 0.1;  // the position change over dt: (1, 0, -2)
  t.rule = floe::VelocityRule::eq16;  // the mean of v and it
  floe::Vec3d a = floe::matched_velocity(t, xs, x0, v, dt);
  EXPECT_NEAR(a.x, 2.0, 1e-12);
  EXPECT_NEAR(a.y, 0.0, 1e-12);
  EXPECT_NEAR(a.z, -1.0, 1e-12);
  t.rule = floe::VelocityRule::pbd;  // it alone
  floe::Vec3d b = floe::matched_velocity(t, xs, x0, v, dt);
  EXPECT_NEAR(b.x, 1.0, 1e-12);
  EXPECT_NEAR(b.z, -2.0, 1e-12);
  t.rule = floe::VelocityRule::rigid_motion;  // V + omega x (xs - c), omega = 2 z
  t.V = floe::Vec3d(0.5, 0, 0), t.omega = floe::Vec3d(0, 0, 2);
  floe::Vec3d c = floe::matched_velocity(t, xs, x0, v, dt);  // xs - c = (0.1, 0, 0)
  EXPECT_NEAR(c.x, 0.5, 1e-12);
  EXPECT_NEAR(c.y, 0.2, 1e-12);
  EXPECT_NEAR(c.z, 0.0, 1e-12);
}

TEST(ShapeMatchKernels, Fig9HoldsOnlyTheParticlesOfTheClampedBox) {
  floe::BodyGoalRow t;
  t.clamped = true;
  t.rest_com = floe::Vec3d(1, 1, 1);
  t.clamp_lo = floe::Vec3d(0, 0, 0), t.clamp_hi = floe::Vec3d(0.6, 2, 2);
  floe::Vec3d xs(5, 5, 5), vs(1, 1, 1);
  EXPECT_TRUE(floe::hold_clamped(t, floe::Vec3d(-0.5, 0, 0), xs, vs));  // rest at (0.5, 1, 1)
  EXPECT_DOUBLE_EQ(xs.x, 0.5);
  EXPECT_DOUBLE_EQ(vs.x, 0.0);
  floe::Vec3d ys(5, 5, 5), ws(1, 1, 1);
  EXPECT_FALSE(floe::hold_clamped(t, floe::Vec3d(0.5, 0, 0), ys, ws));  // rest at (1.5, 1, 1)
  EXPECT_DOUBLE_EQ(ys.x, 5.0);
  t.clamped = false;
  EXPECT_FALSE(floe::hold_clamped(t, floe::Vec3d(-0.5, 0, 0), ys, ws));
}
