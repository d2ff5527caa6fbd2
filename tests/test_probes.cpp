// Probes and grid fields: what they read against a tank at rest (p = rho g
// depth) and a uniform flow; probes.csv continues across a restart; a 2-rank
// frame holds the 1-rank fields; frames of other formats are refused clearly.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/checkpoint.hpp"
#include "io/output.hpp"
#include "io/probes.hpp"
#include "driver/run.hpp"
#include "helpers.hpp"
#include "setup/make_simulation.hpp"
#include "setup/scene_file.hpp"

namespace fs = std::filesystem;

namespace {

using floe::test::quiet_to;
using floe::test::shared_dir;

/// The rows of a CSV after its header, each split at the commas.
std::vector<std::vector<double>> csv_rows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) r.push_back(std::stod(c));
    rows.push_back(r);
  }
  return rows;
}

/// A float dataset of a file, whole.
std::vector<float> read_floats(const std::string& path, const char* name) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  hid_t sp = H5Dget_space(d);
  std::vector<float> v(H5Sget_simple_extent_npoints(sp));
  H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

// The tank of runs/validation/hydrostatic.yaml: 16^3 cells of 1/32 m, water 0.3 m deep.
const double kDepth = 0.3, kRhoG = 1000 * 9.81, kH = 1.0 / 32;

floe::Scene tank(const std::vector<std::string>& more = {}) {
  std::vector<std::string> sets = {
      "time.frames=2",
      "probes=[{name: col, from: [0.25, 0.02, 0.25], to: [0.25, 0.26, 0.25], count: 5}]",
      "output.fields=[pressure, velocity, fraction]"};
  sets.insert(sets.end(), more.begin(), more.end());
  return floe::load_scene(floe::test::source_dir() + "/runs/validation/hydrostatic.yaml", sets);
}

}  // namespace

TEST(Probes, ATankAtRestReadsRhoGDepthInProbesAndFields) {
  FLOE_REQUIRE_BACKEND();
  std::string dir = shared_dir("probe_tank");
  floe::Simulation sim = floe::make_simulation(tank(), MPI_COMM_WORLD, floe::test::backend());
  floe::run(sim, quiet_to(dir));
  if (floe::test::world_rank() != 0) return;
  // Probes: the pressure of the cell holding each point, against rho g (H - y) at its centre.
  std::vector<double> last = csv_rows(dir + "/probes.csv").back();
  ASSERT_EQ(last.size(), 2u + 5 * 5);  // step, time, 5 points x (p, u, v, w, fraction)
  for (int c = 0; c < 5; ++c) {
    double y = 0.02 + c * 0.06, yc = (std::floor(y / kH) + 0.5) * kH;
    double p = last[2 + 5 * c], fraction = last[2 + 5 * c + 4];
    EXPECT_NEAR(p, kRhoG * (kDepth - yc), 0.01 * kRhoG * kDepth) << "point " << c;
    EXPECT_GT(fraction, 0.8) << "point " << c;  // liquid: near 1 (above where FLIP bunches)
  }
  // Fields: every full cell of the frame's pressure against the same law.
  std::string frame = dir + "/frames/frame_000002.h5";
  std::vector<float> p = read_floats(frame, "/fields/pressure"),
                     f = read_floats(frame, "/fields/fraction"),
                     u = read_floats(frame, "/fields/velocity");
  ASSERT_EQ(p.size(), 16u * 16 * 16);
  ASSERT_EQ(u.size(), 3 * p.size());
  double e2 = 0;
  int n = 0;
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i) {
        size_t l = (size_t(k) * 16 + j) * 16 + i;
        double yc = (j + 0.5) * kH;
        if (yc > kDepth - kH || f[l] < 0.99) continue;
        double e = p[l] - kRhoG * (kDepth - yc);
        e2 += e * e, ++n;
      }
  ASSERT_GT(n, 1000);
  EXPECT_LT(std::sqrt(e2 / n), 0.01 * kRhoG * kDepth);
  // The index describes the grid beside the particles.
  std::ifstream x(dir + "/floe.xdmf");
  std::string text((std::istreambuf_iterator<char>(x)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("3DCoRectMesh\" Dimensions=\"17 17 17\""), std::string::npos);
  EXPECT_NE(text.find(":/fields/velocity"), std::string::npos);
}

TEST(Probes, AUniformFlowReadsItsVelocity) {
  FLOE_REQUIRE_BACKEND();
  // A block of water flying free in zero gravity: its velocity is uniform and its pressure zero.
  floe::Scene s = floe::test::scene_from(
      floe::test::free_block_yaml(0.3, -0.2, 0.1) +
      "probes: [{name: c, at: [0.5, 0.5, 0.5]}, {name: off, at: [0.53, 0.41, 0.6]}]\n");
  std::string dir = shared_dir("probe_flow");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::run(sim, quiet_to(dir));
  if (floe::test::world_rank() != 0) return;
  for (const auto& row : csv_rows(dir + "/probes.csv"))
    for (int q = 0; q < 2; ++q) {
      const double* v = row.data() + 2 + 5 * q;
      EXPECT_NEAR(v[1], 0.3, 1e-4);
      EXPECT_NEAR(v[2], -0.2, 1e-4);
      EXPECT_NEAR(v[3], 0.1, 1e-4);
      EXPECT_NEAR(v[0], 0.0, 1.0);  // Pa
      EXPECT_GT(v[4], 0.8);
    }
}

TEST(Probes, ProbesCsvContinuesAcrossARestart) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::backend().backend != floe::Backend::cpu)
    GTEST_SKIP() << "GPU atomics add in no fixed order: bit-identity holds on the CPU backend";
  int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  std::string dir = shared_dir("probe_restart");
  floe::Scene s = tank({"time.frames=4", "output.checkpoint_every=2", "output.checkpoint_minutes=0",
                        "output.checkpoint_keep=5"});
  floe::Simulation a = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::run(a, quiet_to(dir));
  std::string whole;
  if (floe::test::world_rank() == 0) {
    std::ifstream in(dir + "/probes.csv");
    whole.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::string at2;
  for (const auto& e : fs::directory_iterator(dir + "/checkpoints"))
    at2 = at2.empty() ? e.path().string() : std::min(at2, e.path().string());
  floe::Simulation b = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::read_checkpoint(b, at2);
  floe::RunOptions opt = quiet_to(dir);
  opt.resumed = true;
  floe::run(b, opt);
  omp_set_num_threads(threads);
  if (floe::test::world_rank() != 0) return;
  std::ifstream in(dir + "/probes.csv");
  std::string again((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_GT(csv_rows(dir + "/probes.csv").size(), 4u);
  EXPECT_EQ(again, whole);
}

TEST(Fields, TwoRanksWriteTheOneRankFields) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() != 2) GTEST_SKIP() << "needs 2 ranks";
  floe::Scene s = tank({"time.frames=1"});
  std::string two = shared_dir("fields_two");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::run(sim, quiet_to(two));
  if (floe::test::world_rank() != 0) return;
  std::string one = two + "_one";
  fs::remove_all(one);
  floe::Simulation solo = floe::make_simulation(s, MPI_COMM_SELF, floe::test::backend());
  floe::run(solo, quiet_to(one));
  for (const char* name : {"/fields/pressure", "/fields/velocity", "/fields/fraction"}) {
    std::vector<float> a = read_floats(two + "/frames/frame_000001.h5", name),
                       b = read_floats(one + "/frames/frame_000001.h5", name);
    ASSERT_EQ(a.size(), b.size()) << name;
    // The solves agree to their tolerance (rtol 1e-8); the rest is float rounding.
    double scale = std::string(name) == "/fields/pressure" ? kRhoG * kDepth : 1.0, worst = 0;
    for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(double(a[i]) - b[i]));
    EXPECT_LT(worst, 1e-4 * scale) << name;
  }
}

TEST(Frames, OtherFormatsAreRefusedAndOldFramesRead) {
  FLOE_REQUIRE_BACKEND();
  std::string dir = shared_dir("frame_format");
  floe::Simulation sim =
      floe::make_simulation(tank({"time.frames=1"}), MPI_COMM_WORLD, floe::test::backend());
  floe::run(sim, quiet_to(dir));
  if (floe::test::world_rank() != 0) return;
  std::string frame = dir + "/frames/frame_000001.h5";
  const size_t particles = floe::read_frame(frame).position.size();
  ASSERT_GT(particles, 0u);
  auto edit = [&](const std::string& copy, auto change) {
    fs::copy_file(frame, copy, fs::copy_options::overwrite_existing);
    hid_t f = H5Fopen(copy.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    change(f);
    H5Fclose(f);
  };
  // A floe 0.1 frame: no format number.
  edit(dir + "/old.h5", [](hid_t f) { H5Adelete(f, "format_version"); });
  EXPECT_EQ(floe::read_frame(dir + "/old.h5").position.size(), particles);
  edit(dir + "/new.h5", [](hid_t f) {
    int v = 99;
    hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_INT, &v);
    H5Aclose(a);
  });
  try {
    floe::read_frame(dir + "/new.h5");
    FAIL() << "a format-99 frame was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("frame format 99"), std::string::npos) << e.what();
  }
  edit(dir + "/foreign.h5", [](hid_t f) { H5Adelete(f, "version"); });
  EXPECT_THROW(floe::read_frame(dir + "/foreign.h5"), std::runtime_error);
}

TEST(Frames, WrittenInTheBackgroundTheyAreTheFramesOfTheStepLoop) {
  FLOE_REQUIRE_BACKEND();
  int provided = MPI_THREAD_SINGLE;
  MPI_Query_thread(&provided);
  if (provided != MPI_THREAD_MULTIPLE) GTEST_SKIP() << "this MPI gives no MPI_THREAD_MULTIPLE";
  int threads = omp_get_max_threads();
  omp_set_num_threads(1);  // the same particles both ways, bit for bit
  std::string dir = shared_dir("frames_background");
  for (const char* mode : {"false", "true"}) {
    floe::Scene s = tank({"time.frames=3", std::string("output.background=") + mode});
    floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
    floe::RunSummary sum = floe::run(sim, quiet_to(dir + "/" + mode));
    EXPECT_EQ(sum.frames_written, 4);
    EXPECT_EQ(sum.frames_in_background, std::string(mode) == "true");
  }
  omp_set_num_threads(threads);
  if (floe::test::world_rank() != 0) return;
  for (int f = 0; f <= 3; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "/frames/frame_%06d.h5", f);
    for (const char* set : {"/particles/position", "/particles/velocity", "/fields/pressure"}) {
      std::vector<float> a = read_floats(dir + "/false" + name, set),
                         b = read_floats(dir + "/true" + name, set);
      if (floe::test::backend().backend == floe::Backend::cpu) {
        EXPECT_EQ(a, b) << name << " " << set;
        continue;
      }
      // GPU atomics add in no fixed order: the two runs part in the last bits,
      // where a frame of another step, or another field, would part in every value.
      ASSERT_EQ(a.size(), b.size()) << name << " " << set;
      float scale = 0, most = 0;
      for (size_t i = 0; i < a.size(); ++i)
        scale = std::max(scale, std::abs(a[i])), most = std::max(most, std::abs(a[i] - b[i]));
      EXPECT_LE(most, 1e-3f * scale) << name << " " << set;
    }
  }
  std::ifstream a(dir + "/false/floe.xdmf"), b(dir + "/true/floe.xdmf");
  std::string ta((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>()),
      tb((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_EQ(ta.size(), tb.size());
}
