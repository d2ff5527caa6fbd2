// The point functions of kernels/contact_k.hpp (Eqs. 17-20 and the walls'
// hold on rigid bodies), kernels/pressure_k.hpp (the projection of Sec. 3.1
// with a ghost-fluid free surface) kernels/heat_k.hpp (Eq. 21, melting) and kernels/release_k.hpp
// (Alg. 2), called in plain loops against hand-worked cases.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kernels/contact_k.hpp"
#include "kernels/extrapolate_k.hpp"
#include "kernels/heat_k.hpp"
#include "kernels/pressure_k.hpp"
#include "kernels/release_k.hpp"
#include "kernels/transfer_k.hpp"

namespace {

/// One rank's view of a 4^3 domain of cell size 0.25, and its solid marks
/// (every cell outside the domain).
struct SmallGrid {
  floe::GridView v{};
  std::vector<int> solid, cell;
  std::vector<double> frac;
  SmallGrid() {
    for (int a = 0; a < 3; ++a)
      v.lo[a] = 0, v.hi[a] = 4, v.n[a] = 4, v.ex[a] = 4 + 2 * floe::kGhost + 1;
    v.h = 0.25;
    solid.assign(v.count(), 0);
    cell.assign(v.count(), floe::kLiquid);
    frac.assign(v.count(), 1.0);
    for (floe::Index l = 0; l < v.count(); ++l) {
      int i, j, k;
      v.ijk(l, i, j, k);
      bool out = i < 0 || j < 0 || k < 0 || i >= 4 || j >= 4 || k >= 4;
      solid[l] = out;
      if (out) cell[l] = floe::kSolid;
    }
  }
};

}  // namespace

TEST(ContactKernels, Eq17KeepsASolidPointInsideTheShrunkWallsAndStopsItThere) {
  floe::ObstacleList none;
  double hi[3] = {0.9, 0.9, 0.9}, top[3] = {1, 1, 1};
  double q[3] = {0.95, 0.5, 0.05}, u[3] = {2, 1, 3}, pushed[3] = {0, 0, 0};
  floe::keep_off_walls(q, u, 0.1, hi, none, top, 0.1, pushed);
  // Past the high wall on x and the low wall on z: back onto them.
  EXPECT_DOUBLE_EQ(q[0], 0.9);
  EXPECT_DOUBLE_EQ(q[1], 0.5);
  EXPECT_DOUBLE_EQ(q[2], 0.1);
  // Eq. 18's P_0 - P: the move.
  EXPECT_NEAR(pushed[0], -0.05, 1e-15);
  EXPECT_DOUBLE_EQ(pushed[1], 0.0);
  EXPECT_NEAR(pushed[2], 0.05, 1e-15);
  // Moving into the x wall: stopped; along y: kept; away from the z wall: kept.
  EXPECT_DOUBLE_EQ(u[0], 0.0);
  EXPECT_DOUBLE_EQ(u[1], 1.0);
  EXPECT_DOUBLE_EQ(u[2], 3.0);
}

TEST(ContactKernels, AnObstacleGrownByLambdaHPushesOutThroughItsNearestOpenFace) {
  floe::ObstacleList obs;
  obs.n = 1;
  for (int a = 0; a < 3; ++a) obs.lo[0][a] = 0.4, obs.hi[0][a] = 0.6;
  double hi[3] = {0.95, 0.95, 0.95}, top[3] = {1, 1, 1};
  double q[3] = {0.5, 0.5, 0.37}, u[3] = {0, 0, 1}, pushed[3] = {0, 0, 0};
  floe::keep_off_walls(q, u, 0.05, hi, obs, top, 0.05, pushed);
  EXPECT_NEAR(q[2], 0.35, 1e-15);  // out through the low z face, grown by 0.05
  EXPECT_NEAR(pushed[2], -0.02, 1e-15);
  EXPECT_DOUBLE_EQ(u[2], 0.0);
}

TEST(ContactKernels, Fig4aFrictionTakesTheShareDOfTheVelocityAlongTheWall) {
  double u[3] = {1.0, -2.0, 4.0}, pushed[3] = {0.0, 0.01, 0.0};  // pushed up off the floor
  floe::wall_friction(u, pushed, 0.25);
  EXPECT_DOUBLE_EQ(u[0], 0.75);
  EXPECT_DOUBLE_EQ(u[1], -2.0);  // the normal component is the contact's (Eq. 18)
  EXPECT_DOUBLE_EQ(u[2], 3.0);
}

TEST(ContactKernels, OwnedCellOfAPoint) {
  SmallGrid g;
  floe::Vec3f in{0.3f, 0.6f, 0.9f}, out{1.1f, 0.5f, 0.5f};
  EXPECT_EQ(floe::owned_cell_of(g.v, in), g.v.idx(1, 2, 3));
  EXPECT_EQ(floe::owned_cell_of(g.v, out), -1);
}

TEST(ContactKernels, BesideSolidMarksTheCellsNextToAWall) {
  SmallGrid g;
  EXPECT_TRUE(floe::beside_solid(g.v, g.solid.data(), g.v.idx(0, 2, 2)));
  EXPECT_TRUE(floe::beside_solid(g.v, g.solid.data(), g.v.idx(2, 2, 3)));
  EXPECT_FALSE(floe::beside_solid(g.v, g.solid.data(), g.v.idx(1, 2, 2)));
}

TEST(ContactKernels, TheWallPushOnAParticleIsItsShareOfTheWallCellsPressure) {
  SmallGrid g;
  double o[6];
  // A corner cell touches the walls x = 0, y = 0 and z = 0: each pushes P / n.
  floe::wall_push_share(g.v, g.solid.data(), 8.0, 4, g.v.idx(0, 0, 0), o);
  EXPECT_DOUBLE_EQ(o[0], 2.0);  // from below on x, along +x
  EXPECT_DOUBLE_EQ(o[1], 0.0);
  EXPECT_DOUBLE_EQ(o[2], 2.0);
  EXPECT_DOUBLE_EQ(o[4], 2.0);
  floe::wall_push_share(g.v, g.solid.data(), 8.0, 4, g.v.idx(3, 1, 2), o);
  EXPECT_DOUBLE_EQ(o[1], 2.0);  // the wall x = 1 pushes along -x
  for (int w : {0, 2, 3, 4, 5}) EXPECT_DOUBLE_EQ(o[w], 0.0) << w;
  floe::wall_push_share(g.v, g.solid.data(), 8.0, 4, g.v.idx(1, 1, 1), o);  // inside
  for (int w = 0; w < 6; ++w) EXPECT_DOUBLE_EQ(o[w], 0.0) << w;
}

TEST(ContactKernels, AWallsContactRowHoldsItsPushMomentAndPatch) {
  // A push of 2 along +y (the floor, w = 2) on a particle at r from the centre.
  double push[6] = {0, 0, 2, 0, 0, 0}, row[6 * floe::kWallRow] = {};
  floe::wall_contact_rows(push, floe::Vec3d(0.1, -0.2, 0.3), row);
  const double* f = row + 2 * floe::kWallRow;
  EXPECT_DOUBLE_EQ(f[0], 2.0);
  EXPECT_DOUBLE_EQ(f[1], -0.6);  // r x (0, 2, 0)
  EXPECT_DOUBLE_EQ(f[2], 0.0);
  EXPECT_DOUBLE_EQ(f[3], 0.2);
  EXPECT_DOUBLE_EQ(f[4], 1.0);
  EXPECT_DOUBLE_EQ(f[5], 0.3);  // along z, then x (the axes after y)
  EXPECT_DOUBLE_EQ(f[6], 0.1);
  EXPECT_DOUBLE_EQ(f[7], 0.09);
  EXPECT_DOUBLE_EQ(f[8], 0.01);
  for (int w : {0, 1, 3, 4, 5})
    for (int k = 0; k < floe::kWallRow; ++k) EXPECT_EQ(row[floe::kWallRow * w + k], 0.0) << w;
}

namespace {
/// The floor's contact row of a body touching it with particles at x, z in
/// {-0.45, -0.35, ..., 0.45} (or x = 0.45 alone: an edge), y = -0.5, each pushed by 1.
std::vector<double> floor_row(bool edge) {
  std::vector<double> row(6 * floe::kWallRow, 0.0);
  double push[6] = {0, 0, 1, 0, 0, 0};
  for (int i = 0; i < 10; ++i)
    for (int k = 0; k < 10; ++k) {
      if (edge && i != 9) continue;
      double one[6 * floe::kWallRow] = {};
      floe::wall_contact_rows(push, floe::Vec3d(-0.45 + 0.1 * i, -0.5, -0.45 + 0.1 * k), one);
      for (size_t j = 0; j < row.size(); ++j) row[j] += one[j];
    }
  return std::vector<double>(row.begin() + 2 * floe::kWallRow, row.begin() + 3 * floe::kWallRow);
}
}  // namespace

TEST(ContactKernels, AFloorHoldsABodyFlatOnItAgainstTurningUntilItWouldTip) {
  std::vector<double> flat = floor_row(false);
  // A small turn about x and z: cancelled; the floor cannot hold a turn about y.
  floe::Vec3d t = floe::patch_turn(flat.data(), 2, 100.0, floe::Vec3d(0.3, 0.05, -0.2));
  EXPECT_NEAR(t.x, -0.3, 1e-12);
  EXPECT_NEAR(t.y, 0.0, 1e-12);
  EXPECT_NEAR(t.z, 0.2, 1e-12);
  // Past what the push can do at the patch's edge (its offsets' mean + sqrt(3)
  // deviations, sqrt(3 * 0.01 * 99 / 12) = 0.4975): no more than that.
  t = floe::patch_turn(flat.data(), 2, 100.0, floe::Vec3d(100, 0, 0));
  EXPECT_NEAR(t.x, -100 * std::sqrt(3 * 0.01 * 99 / 12), 1e-9);
  // Nothing kept, nothing held.
  t = floe::patch_turn(flat.data(), 2, 0.0, floe::Vec3d(0.3, 0, 0));
  EXPECT_EQ(t.x, 0.0);
  // On an edge along z at x = 0.45 it still turns about the edge (z), but not across it.
  std::vector<double> edge = floor_row(true);
  t = floe::patch_turn(edge.data(), 2, 10.0, floe::Vec3d(0.3, 0, -0.2));
  EXPECT_NEAR(t.x, -0.3, 1e-12);
  EXPECT_NEAR(t.z, 0.0, 1e-6);  // the line's deviation across it is rounding
}

TEST(ContactKernels, TurnedRotatesByTheAngleAboutTheAxis) {
  floe::Vec3d r = floe::turned(floe::Vec3d(0, 0, 0.5 * M_PI), floe::Vec3d(1, 0, 2));
  EXPECT_NEAR(r.x, 0.0, 1e-12);
  EXPECT_NEAR(r.y, 1.0, 1e-12);
  EXPECT_NEAR(r.z, 2.0, 1e-12);
  r = floe::turned(floe::Vec3d(), floe::Vec3d(1, 2, 3));
  EXPECT_EQ(r.y, 2.0);
}

TEST(PressureKernels, GhostFluidThetaPlacesTheSurfaceWhereTheFractionIsHalf) {
  EXPECT_DOUBLE_EQ(floe::ghost_theta(1.0, 0.0), 0.5);
  EXPECT_DOUBLE_EQ(floe::ghost_theta(0.8, 0.2), 0.5);
  EXPECT_DOUBLE_EQ(floe::ghost_theta(0.7, 0.3), 0.5);
  EXPECT_NEAR(floe::ghost_theta(0.9, 0.4), 0.8, 1e-15);
  EXPECT_DOUBLE_EQ(floe::ghost_theta(0.5, 0.0), 0.01);  // clamped: well posed
  EXPECT_DOUBLE_EQ(floe::ghost_theta(1.0, 0.6), 1.0);
}

TEST(PressureKernels, DiagonalCountsOpenFacesAndAirFacesOverTheta) {
  SmallGrid g;
  std::vector<double> c0(g.v.count(), 1.0), c1(g.v.count(), 1.0), c2(g.v.count(), 1.0);
  const double* coef[3] = {c0.data(), c1.data(), c2.data()};
  floe::Index l = g.v.idx(1, 1, 1);
  EXPECT_DOUBLE_EQ(floe::pressure_diagonal(g.v, g.cell.data(), g.frac.data(), coef, l), 6.0);
  // An air neighbour above on y, the surface half-way (theta 1/2): 5 + 1/0.5.
  floe::Index up = g.v.idx(1, 2, 1);
  g.cell[up] = floe::kAir;
  g.frac[up] = 0.0;
  EXPECT_DOUBLE_EQ(floe::pressure_diagonal(g.v, g.cell.data(), g.frac.data(), coef, l), 7.0);
  // A wall cell's faces carry no coupling: the corner has 3 open faces.
  EXPECT_DOUBLE_EQ(
      floe::pressure_diagonal(g.v, g.cell.data(), g.frac.data(), coef, g.v.idx(0, 0, 0)), 3.0);
  // The ghost pressure across that face is P (1 - 1/theta).
  std::vector<double> P(g.v.count(), 2.0);
  EXPECT_DOUBLE_EQ(floe::side_pressure(g.cell.data(), g.frac.data(), P.data(), up, l), -2.0);
}

TEST(PressureKernels, DivergenceOfAUniformAndALinearFlow) {
  SmallGrid g;
  std::vector<double> u0(g.v.count()), u1(g.v.count(), 3.0), u2(g.v.count(), -1.0);
  for (floe::Index l = 0; l < g.v.count(); ++l) {
    int i, j, k;
    g.v.ijk(l, i, j, k);
    u0[l] = 0.5 * i;  // u_x = 2 x (faces at x = i h): h div u = 0.5
  }
  const double* u[3] = {u0.data(), u1.data(), u2.data()};
  EXPECT_DOUBLE_EQ(floe::cell_divergence(g.v, u, g.v.idx(2, 1, 3)), 0.5);
}

TEST(PressureKernels, TheDensityTargetGivesBackExcessAndFillsHolesAwayFromTheSurface) {
  SmallGrid g;
  floe::Index l = g.v.idx(1, 1, 1), m = g.v.idx(1, 2, 1);
  g.frac[l] = 1.2;
  EXPECT_DOUBLE_EQ(floe::density_target(g.v, g.cell.data(), g.frac.data(), l, 0.5), 0.1);
  g.frac[l] = 0.9;  // a hole inside the liquid draws particles in
  EXPECT_DOUBLE_EQ(floe::density_target(g.v, g.cell.data(), g.frac.data(), l, 0.5), -0.05);
  g.cell[m] = floe::kAir;  // beside air it is the surface: left partly empty
  EXPECT_EQ(floe::density_target(g.v, g.cell.data(), g.frac.data(), l, 0.5), 0.0);
  g.frac[l] = 1.2;  // but an over-full surface cell still gives back its excess
  EXPECT_DOUBLE_EQ(floe::density_target(g.v, g.cell.data(), g.frac.data(), l, 0.5), 0.1);
}

TEST(PressureKernels, AProjectedFaceLosesThePressureDifferenceAndAWallFaceStops) {
  SmallGrid g;
  std::vector<double> P(g.v.count(), 0.0);
  floe::Index l = g.v.idx(2, 1, 1), m = g.v.idx(1, 1, 1);  // x face between m and l
  P[l] = 3.0, P[m] = 5.0;
  double u = 1.0;
  EXPECT_TRUE(floe::projected_face(g.v, g.solid.data(), g.cell.data(), g.frac.data(), P.data(),
                                   0.5, 0, l, u));
  EXPECT_DOUBLE_EQ(u, 1.0 - 0.5 * (3.0 - 5.0));  // u -= coef (P_1 - P_0)
  // Beside air at the surface (theta 1/2): the air side takes the ghost P_m (1 - 1/theta).
  g.cell[l] = floe::kAir, g.frac[l] = 0.0;
  u = 0.0;
  EXPECT_TRUE(floe::projected_face(g.v, g.solid.data(), g.cell.data(), g.frac.data(), P.data(),
                                   1.0, 0, l, u));
  EXPECT_DOUBLE_EQ(u, -(5.0 * (1.0 - 2.0) - 5.0));
  // A wall face takes the wall's velocity; a face between air cells holds nothing.
  u = 7.0;
  EXPECT_TRUE(floe::projected_face(g.v, g.solid.data(), g.cell.data(), g.frac.data(), P.data(),
                                   1.0, 0, g.v.idx(0, 1, 1), u));
  EXPECT_EQ(u, 0.0);
  g.cell[m] = floe::kAir;
  u = 7.0;
  EXPECT_FALSE(floe::projected_face(g.v, g.solid.data(), g.cell.data(), g.frac.data(), P.data(),
                                    1.0, 0, l, u));
  EXPECT_EQ(u, 7.0);
}

TEST(ExtrapolateKernels, AFaceOfALayerTakesTheMeanOfTheNeighboursValidBeforeIt) {
  // A 5 x 5 x 5 block of faces; the centre (2, 2, 2) has valid neighbours at
  // -x (1, value 2) and +y (1, value 4) and one of this layer at +z (mark 3).
  const floe::Index sy = 5, sz = 25;
  std::vector<double> u(125, 0.0);
  std::vector<int> valid(125, 0);
  floe::Index c = 2 + 2 * sy + 2 * sz;
  valid[c - 1] = 1, u[c - 1] = 2.0;
  valid[c + sy] = 1, u[c + sy] = 4.0;
  valid[c + sz] = 3, u[c + sz] = 100.0;
  double out = 0;
  EXPECT_TRUE(floe::grown_face(u.data(), valid.data(), c, sy, sz, 3, out));
  EXPECT_DOUBLE_EQ(out, 3.0);
  valid[c] = 1;  // a valid face keeps its value
  EXPECT_FALSE(floe::grown_face(u.data(), valid.data(), c, sy, sz, 3, out));
  // No valid neighbour: nothing.
  EXPECT_FALSE(floe::grown_face(u.data(), valid.data(), 1 + sy + sz, sy, sz, 3, out));
}

TEST(PressureKernels, TwoPhaseFaceDensityIsTheHarmonicBlend) {
  EXPECT_DOUBLE_EQ(floe::two_phase_coef(1.0, 1.0, 1000.0), 1.0);
  EXPECT_DOUBLE_EQ(floe::two_phase_coef(0.0, 1.0, 1000.0), 1000.0);
  EXPECT_NEAR(floe::two_phase_coef(0.5, 1.0, 1000.0), 1.0 / (0.5 + 0.0005), 1e-12);
}

TEST(ContactKernels, Eqs19And20StopTheApproachAndHandTheImpulseToTheBody) {
  // Fluid at (0, 1, 0) moving (1, -2, 0) toward a solid particle at the origin
  // moving (0, 1, 0): the normal is +y, the relative normal velocity -3.
  floe::Vec3d v(1, -2, 0), f;
  ASSERT_TRUE(floe::stop_penetration(floe::Vec3d(0, 1, 0), v, floe::Vec3d(0, 0, 0),
                                     floe::Vec3d(0, 1, 0), 0.5, f));
  EXPECT_DOUBLE_EQ(v.x, 1.0);   // the tangential part stays
  EXPECT_DOUBLE_EQ(v.y, 1.0);   // the normal part now moves with the solid
  EXPECT_DOUBLE_EQ(f.y, -1.5);  // m v_n n: the body is pushed away from the fluid
  EXPECT_DOUBLE_EQ(f.x, 0.0);
  // Separating: nothing changes.
  floe::Vec3d w(0, 2, 0), g(7, 7, 7);
  EXPECT_FALSE(floe::stop_penetration(floe::Vec3d(0, 1, 0), w, floe::Vec3d(0, 0, 0),
                                      floe::Vec3d(0, 1, 0), 0.5, g));
  EXPECT_DOUBLE_EQ(w.y, 2.0);
  EXPECT_DOUBLE_EQ(g.x, 7.0);
}

TEST(HeatKernels, FaceDiffusivityIsTheMeanOrTheFreeSidesNextToASource) {
  EXPECT_DOUBLE_EQ(floe::face_diffusivity(floe::kLiquid, floe::kLiquid, 1.0, 3.0), 2.0);
  EXPECT_DOUBLE_EQ(floe::face_diffusivity(floe::kHeldCell, floe::kLiquid, 1.0, 3.0), 3.0);
  EXPECT_DOUBLE_EQ(floe::face_diffusivity(floe::kLiquid, floe::kHeldCell, 1.0, 3.0), 1.0);
}

TEST(HeatKernels, Eq21RowOfACellBesideAHeldSource) {
  SmallGrid g;
  std::vector<int> kind(g.v.count(), floe::kLiquid);
  std::vector<double> k0(g.v.count(), 0.5), k1(g.v.count(), 0.5), k2(g.v.count(), 0.5);
  std::vector<double> held(g.v.count(), 0.0);
  floe::Index l = g.v.idx(1, 1, 1), src = g.v.idx(2, 1, 1);
  kind[src] = floe::kHeldCell;
  held[src] = 100.0;
  const double* kf[3] = {k0.data(), k1.data(), k2.data()};
  double diag = 0, rhs = 0;
  floe::heat_row(g.v, kind.data(), kf, held.data(), 2.0, 10.0, l, diag, rhs);
  // m + 6 k on the diagonal; m T plus k times the source's 100 on the right.
  EXPECT_DOUBLE_EQ(diag, 2.0 + 6 * 0.5);
  EXPECT_DOUBLE_EQ(rhs, 2.0 * 10.0 + 0.5 * 100.0);
}

TEST(HeatKernels, ParticleTemperatureBlendsLikeEq3) {
  // FLIP: 20 + 5; PIC: the grid's 30; ratio 0.95.
  EXPECT_DOUBLE_EQ(floe::blended_temperature(20.0, 5.0, 30.0, 0.95), 0.95 * 25.0 + 0.05 * 30.0);
  EXPECT_DOUBLE_EQ(floe::blended_temperature(20.0, 5.0, 30.0, 1.0), 25.0);
  EXPECT_DOUBLE_EQ(floe::blended_temperature(20.0, 5.0, 30.0, 0.0), 30.0);
}

TEST(HeatKernels, AParticleMeltsAtItsMeltingPointIntoItsMeltMaterial) {
  floe::MaterialTable t{};
  t.melting_point[1] = 0.0f, t.melts_into[1] = 0;
  int body = 3, material = 1;
  EXPECT_FALSE(floe::melt_particle(t, -0.5f, body, material));
  EXPECT_EQ(body, 3);
  EXPECT_TRUE(floe::melt_particle(t, 0.0f, body, material));
  EXPECT_EQ(body, -1);
  EXPECT_EQ(material, 0);
  EXPECT_FALSE(floe::melt_particle(t, 50.0f, body, material));  // already fluid
}

TEST(ReleaseKernels, Alg2ReleasesWhatStraysPastCMeanDistancesAndPutsItNearTheCentre) {
  floe::ReleaseRow t;
  t.on = true, t.c = 2.0, t.mean_distance = 0.1, t.com = floe::Vec3d(1, 1, 1);
  EXPECT_FALSE(floe::strays(t, floe::Vec3d(1.15, 1, 1)));  // 0.15 <= 0.2
  EXPECT_TRUE(floe::strays(t, floe::Vec3d(1, 1.25, 1)));   // 0.25 > 0.2
  t.on = false;
  EXPECT_FALSE(floe::strays(t, floe::Vec3d(5, 5, 5)));
  t.on = true;
  double h = 0.05;
  floe::Vec3d a = floe::released_position(t, 42, 7, h), b = floe::released_position(t, 42, 7, h);
  floe::Vec3d other = floe::released_position(t, 43, 7, h);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(std::fabs(a[k] - 1.0), 0.5 * h) << k;
    EXPECT_EQ(a[k], b[k]) << k;  // the same particle and step: the same place
  }
  EXPECT_NE(a.x, other.x);  // another particle: another place
}

TEST(TransferKernels, Eq3BlendsFlipAndPic) {
  // The particle moves at 2, the grid went from 1 to 1.5: FLIP 2.5, PIC 1.5.
  EXPECT_DOUBLE_EQ(floe::flip_pic(2.0, 1.5, 1.0, 1.0), 2.5);
  EXPECT_DOUBLE_EQ(floe::flip_pic(2.0, 1.5, 1.0, 0.0), 1.5);
  EXPECT_DOUBLE_EQ(floe::flip_pic(2.0, 1.5, 1.0, 0.95), 0.95 * 2.5 + 0.05 * 1.5);
}
