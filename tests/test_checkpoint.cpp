// Checkpoints: a restart continues the run exactly; it works on another rank
// count; bad or damaged files are refused with a clear error. One run a folder.
#include <gtest/gtest.h>
#include <omp.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <hdf5.h>

#include "io/checkpoint.hpp"
#include "io/hdf5_io.hpp"
#include "io/output.hpp"
#include "io/output_lock.hpp"
#include "driver/run.hpp"
#include "helpers.hpp"
#include "setup/make_simulation.hpp"
#include "setup/scene_file.hpp"

namespace fs = std::filesystem;

namespace {

using floe::test::quiet_to;
using floe::test::shared_dir;

/// transfer: flip or apic, "+predict" with flip.predict_pressure on (its
/// pressure comes back from the checkpoint, its walls from the scene).
floe::Scene oil_drop(int frames, const std::string& transfer = "flip") {
  std::string t = transfer.substr(0, transfer.find('+'));
  bool predict = t != transfer;
  return floe::load_scene(floe::test::source_dir() + "/runs/validation/oil_drop.yaml",
                          {"time.frames=" + std::to_string(frames), "output.checkpoint_every=3",
                           "output.checkpoint_minutes=0", "output.checkpoint_keep=5",
                           "flip.transfer=" + t,
                           std::string("flip.predict_pressure=") + (predict ? "true" : "false")});
}

/// Everything of the particles, sorted by id, on the calling rank's share.
std::vector<std::array<float, 6>> state(floe::Simulation& sim) {
  floe::HostParticles hp = floe::to_host(sim.particles);
  std::vector<std::pair<std::int64_t, std::array<float, 6>>> rows;
  for (size_t p = 0; p < hp.x.size(); ++p)
    rows.push_back({hp.id[p], {hp.x[p].x, hp.x[p].y, hp.x[p].z, hp.v[p].x, hp.v[p].y, hp.v[p].z}});
  std::sort(rows.begin(), rows.end(), [](auto& a, auto& b) { return a.first < b.first; });
  std::vector<std::array<float, 6>> out;
  for (auto& r : rows) out.push_back(r.second);
  return out;
}

}  // namespace

class RestartTransfers : public testing::TestWithParam<std::string> {};

TEST_P(RestartTransfers, ContinuesBitForBit) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::backend().backend != floe::Backend::cpu)
    GTEST_SKIP() << "GPU atomics add in no fixed order: bit-identity holds on the CPU backend";
  // OpenMP atomics add in no fixed order either: one thread per rank.
  int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  std::string dir = shared_dir("restart_" + GetParam());
  floe::Scene s = oil_drop(6, GetParam());  // checkpoints after frames 3 and 6
  floe::Simulation a = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::run(a, quiet_to(dir + "/a"));
  std::string at3;
  for (const auto& e : fs::directory_iterator(dir + "/a/checkpoints"))  // the older of the two
    at3 = at3.empty() ? e.path().string() : std::min(at3, e.path().string());
  floe::Simulation b = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::read_checkpoint(b, at3);
  EXPECT_EQ(b.frame, 3);
  floe::RunOptions opt = quiet_to(dir + "/b");
  opt.resumed = true;
  floe::run(b, opt);
  omp_set_num_threads(threads);
  EXPECT_EQ(b.step, a.step);
  EXPECT_EQ(b.time, a.time);
  EXPECT_EQ(b.report.released, a.report.released);
  std::vector<std::array<float, 6>> sa = state(a), sb = state(b);
  ASSERT_EQ(sa.size(), sb.size());
  EXPECT_EQ(std::memcmp(sa.data(), sb.data(), sa.size() * sizeof(sa[0])), 0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(a.bodies[0].com[k], b.bodies[0].com[k]);
  if (GetParam().rfind("apic", 0) == 0) {  // the affine columns came back too
    floe::HostParticles ha = floe::to_host(a.particles), hb = floe::to_host(b.particles);
    ASSERT_TRUE(ha.columns.affine);
    std::vector<std::pair<std::int64_t, std::array<float, 9>>> ra, rb;
    for (auto* r : {&ra, &rb}) {
      floe::HostParticles& h = r == &ra ? ha : hb;
      for (size_t p = 0; p < h.x.size(); ++p) {
        std::array<float, 9> c;
        for (int k = 0; k < 3; ++k) c[3 * k] = h.c[k][p].x, c[3 * k + 1] = h.c[k][p].y, c[3 * k + 2] = h.c[k][p].z;
        r->push_back({h.id[p], c});
      }
      std::sort(r->begin(), r->end(), [](auto& x, auto& y) { return x.first < y.first; });
    }
    ASSERT_EQ(ra.size(), rb.size());
    for (size_t p = 0; p < ra.size(); ++p) ASSERT_EQ(ra[p].second, rb[p].second) << "particle " << ra[p].first;
  }
}

INSTANTIATE_TEST_SUITE_P(Checkpoint, RestartTransfers,
                         testing::Values("flip", "apic", "flip+predict"),
                         [](const testing::TestParamInfo<std::string>& i) {
                           return i.param == "flip+predict" ? std::string("flip_predict") : i.param;
                         });

TEST(Checkpoint, ARunOnTwoRanksRestartsOnOne) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() != 2) GTEST_SKIP() << "needs 2 ranks";
  std::string dir = shared_dir("ranks");
  floe::Scene s = oil_drop(3);
  floe::Simulation two = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::run(two, quiet_to(dir));
  floe::Totals t2 = floe::measure(two);
  std::string ckpt = floe::latest_checkpoint(dir);
  ASSERT_FALSE(ckpt.empty());
  if (floe::test::world_rank() != 0) return;
  floe::Simulation one = floe::make_simulation(s, MPI_COMM_SELF, floe::test::backend());
  floe::read_checkpoint(one, ckpt);
  floe::Totals t1 = floe::measure(one);
  EXPECT_EQ(t1.particles, t2.particles);
  EXPECT_NEAR(t1.kinetic_energy, t2.kinetic_energy, 1e-12 * t2.kinetic_energy);  // sum order
  EXPECT_EQ(one.step, two.step);
  EXPECT_EQ(one.bodies[0].members, two.bodies[0].members);
  // It goes on from there.
  one.scene.time.frames = 5;
  floe::RunOptions opt = floe::test::unwritten(5);
  floe::RunSummary r = floe::run(one, opt);
  EXPECT_EQ(r.steps, 5);
  EXPECT_TRUE(floe::measure(one).finite);
}

namespace {

/// Sets every entry of the integer dataset `name` in the HDF5 file `path` to
/// `value` and signs it anew (the checksum recomputed), so that what the reader
/// meets is a well-formed file with a wrong value, not damage.
void overwrite_ints(const std::string& path, const char* name, int value) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT), space = H5Dget_space(d);
  std::vector<int> v(H5Sget_simple_extent_npoints(space), value);
  H5Dwrite(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  std::uint64_t sum = floe::h5::row_checksum(v.data(), 0, (long long)v.size(), sizeof(int));
  hid_t a = H5Aopen(d, "checksum", H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_UINT64, &sum);
  H5Aclose(a);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
}

/// Overwrites `bytes` bytes of the raw data of dataset `name` (contiguous in the
/// file) with random ones, from its middle, as a disk or a copy can damage it.
void damage_dataset(const std::string& path, const char* name, size_t bytes) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  haddr_t at = H5Dget_offset(d);
  hsize_t size = H5Dget_storage_size(d);
  H5Dclose(d);
  H5Fclose(f);
  ASSERT_NE(at, HADDR_UNDEF);
  bytes = std::min<size_t>(bytes, size);
  std::fstream io(path, std::ios::in | std::ios::out | std::ios::binary);
  io.seekp(std::streamoff(at + (size - bytes) / 2));
  std::mt19937 random(7);
  for (size_t i = 0; i < bytes; ++i) io.put(char(random() & 0xff));
}

}  // namespace

TEST(Checkpoint, BadFilesAreRefusedWithTheReason) {
  FLOE_REQUIRE_BACKEND();
  std::string dir = shared_dir("bad");
  floe::Scene s = oil_drop(3);
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::run(sim, quiet_to(dir));
  std::string good = floe::latest_checkpoint(dir);
  std::string truncated = dir + "/truncated.h5", text = dir + "/text.h5";
  std::string grid = dir + "/rank_grid.h5", planes = dir + "/planes.h5";
  if (floe::test::world_rank() == 0) {
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    std::ofstream(text) << "not a checkpoint\n";
    // A rank grid of another rank count; cut planes that leave cells out.
    fs::copy_file(good, grid, fs::copy_options::overwrite_existing);
    fs::copy_file(good, planes, fs::copy_options::overwrite_existing);
    overwrite_ints(grid, "/particles/rank_grid", 3);
    overwrite_ints(planes, "/particles/cuts", 1);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  auto refused = [&](const floe::Scene& scene, const std::string& path, const std::string& why) {
    floe::Simulation fresh = floe::make_simulation(scene, MPI_COMM_WORLD, floe::test::backend());
    try {
      floe::read_checkpoint(fresh, path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const floe::CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  refused(s, dir + "/missing.h5", "no such file");
  refused(s, text, "not a readable HDF5 file");
  refused(s, truncated, "");
  refused(s, dir + "/frames/frame_000001.h5", "not a floe checkpoint");
  floe::Scene other = oil_drop(4);
  refused(other, good, "written for another scene");
  floe::Scene apic = s;  // the same scene file where a default transfer changed since
  apic.flip.transfer = floe::Transfer::apic;
  refused(apic, good, "written with flip.transfer flip");
  refused(s, grid, "its rank grid is not one of");
  refused(s, planes, "its cut planes do not span the grid");
  floe::Simulation ok = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  EXPECT_NO_THROW(floe::read_checkpoint(ok, good));
}

TEST(Checkpoint, ADamagedCheckpointIsRefusedAndTheOneBeforeItTaken) {
  FLOE_REQUIRE_BACKEND();
  std::string dir = shared_dir("damaged");
  floe::Scene s = oil_drop(9);  // checkpoints at frames 3, 6 and 9
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::run(sim, quiet_to(dir));
  std::vector<std::string> all = floe::checkpoints_newest_first(dir);
  ASSERT_GE(all.size(), 3u);
  // The newest: 64 KiB of the positions' bytes (or all of them) overwritten; the
  // one before it cut to half its length.
  if (floe::test::world_rank() == 0) {
    damage_dataset(all[0], "/particles/x", 64 << 10);
    std::ifstream in(all[1], std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    std::ofstream(all[1], std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  floe::Simulation one = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  try {
    floe::read_checkpoint(one, all[0]);
    ADD_FAILURE() << all[0] << " was accepted";
  } catch (const floe::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("damaged: /particles/x does not match its checksum"),
              std::string::npos) << e.what();
  }
  // A frame damaged the same way is refused by its reader (floe mesh, floe render).
  std::string frame = dir + "/frames/frame_000002.h5";
  if (floe::test::world_rank() == 0) {
    damage_dataset(frame, "/particles/velocity", 64 << 10);
    try {
      floe::read_frame(frame);
      ADD_FAILURE() << frame << " was read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("damaged: /particles/velocity"), std::string::npos)
          << e.what();
    }
    EXPECT_NO_THROW(floe::read_frame(dir + "/frames/frame_000001.h5"));
  }
  // From the folder: both refused with their reasons, the third taken.
  std::vector<std::string> refused;
  floe::Simulation back = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  EXPECT_EQ(floe::read_newest_checkpoint(back, dir, refused), all[2]);
  ASSERT_EQ(refused.size(), 2u);
  EXPECT_NE(refused[0].find(all[0]), std::string::npos) << refused[0];
  EXPECT_NE(refused[1].find(all[1]), std::string::npos) << refused[1];
  floe::Simulation direct = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::read_checkpoint(direct, all[2]);
  EXPECT_EQ(back.step, direct.step);
  EXPECT_EQ(floe::measure(back).kinetic_energy, floe::measure(direct).kinetic_energy);
}

TEST(Checkpoint, AFailedSolveLeavesTheLastGoodStateInACheckpoint) {
  FLOE_REQUIRE_BACKEND();
  // Two Jacobi-CG iterations cannot reach 1e-6: the first step fails after its retries.
  std::string dir = shared_dir("failure");
  floe::Scene s = floe::test::scene_from(floe::test::dam_break_yaml(16, 8, 8),
                                         {"pressure.solver=jacobi", "pressure.max_iterations=2"});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  std::string message;
  try {
    floe::run(sim, quiet_to(dir));
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  std::string path = floe::latest_checkpoint(dir);
  ASSERT_FALSE(path.empty()) << message;
  EXPECT_NE(message.find("the state before it is in " + path), std::string::npos) << message;
  floe::Simulation back = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::read_checkpoint(back, path);
  EXPECT_EQ(back.step, 0);
  EXPECT_EQ(state(back), state(sim));  // the particles as they were before the failed step
}

namespace {

/// Writes a lock file naming `host` and `pid`, last touched `age` seconds ago.
void plant_lock(const std::string& dir, const std::string& host, long pid, int age) {
  fs::create_directories(dir);
  std::string path = dir + "/floe.lock";
  std::ofstream(path) << host << " " << pid << " 2026-01-01 00:00:00\n";
  fs::last_write_time(path, fs::last_write_time(path) - std::chrono::seconds(age));
}

/// The pid of a process that has ended (a child that exited and was reaped).
long gone_pid() {
  pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  return long(child);
}

}  // namespace

TEST(OutputLock, ASecondRunOnAFolderInUseIsRefusedAndAStaleLockTakenOver) {
  FLOE_REQUIRE_BACKEND();
  std::string dir = shared_dir("lock");
  floe::Scene s = oil_drop(1);
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  auto lock_is_gone = [&] {
    MPI_Barrier(MPI_COMM_WORLD);  // rank 0 releases it
    return !fs::exists(dir + "/floe.lock");
  };
  // A live run on this host (rank 0's process) holds it: refused, nothing written.
  long pid = long(getpid());
  MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  if (floe::test::world_rank() == 0) plant_lock(dir, host, pid, 0);
  MPI_Barrier(MPI_COMM_WORLD);
  floe::Simulation a = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  try {
    floe::run(a, quiet_to(dir));
    ADD_FAILURE() << "a run on a folder in use went ahead";
  } catch (const floe::OutputBusy& e) {
    std::string want = "pid " + std::to_string(pid) + " on host " + host;
    EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir + "/diagnostics.csv"));
  EXPECT_FALSE(fs::exists(dir + "/frames"));
  // Left by a run whose pid is gone: taken over; released at the end.
  MPI_Barrier(MPI_COMM_WORLD);
  if (floe::test::world_rank() == 0) plant_lock(dir, host, gone_pid(), 0);
  MPI_Barrier(MPI_COMM_WORLD);
  floe::Simulation b = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  EXPECT_NO_THROW(floe::run(b, quiet_to(dir)));
  EXPECT_TRUE(lock_is_gone());
  // Another host's lock: live while it is touched, stale once it is not.
  for (int age : {0, 2 * floe::OutputLock::kStaleSeconds}) {
    MPI_Barrier(MPI_COMM_WORLD);
    if (floe::test::world_rank() == 0) plant_lock(dir, "elsewhere.example", 1, age);
    MPI_Barrier(MPI_COMM_WORLD);
    floe::Simulation c = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
    bool refused = false;
    try {
      floe::run(c, quiet_to(dir));
    } catch (const floe::OutputBusy&) {
      refused = true;
    }
    EXPECT_EQ(refused, age == 0) << "lock touched " << age << " s ago";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (floe::test::world_rank() == 0) fs::remove(dir + "/floe.lock");
}
