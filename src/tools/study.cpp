#include "tools/study.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "driver/invariants.hpp"
#include "setup/make_simulation.hpp"
#include "setup/scene_file.hpp"
#include "tools/metrics.hpp"
#include "io/output.hpp"
#include "driver/run.hpp"
#include "model/scene.hpp"

namespace floe {

namespace fs = std::filesystem;

const std::vector<std::string>& study_metrics() {
  static const std::vector<std::string> m = {"volume_drift", "hydrostatic_error", "front_error",
                                             "rigid_error",  "penetration",       "energy_drift",
                                             "spin_loss"};
  return m;
}

namespace {

/// Where plot_study.py is: $FLOE_SOURCE_DIR/scripts, else beside an installed
/// floe (PREFIX/bin/floe -> PREFIX/share/floe/scripts), else the source tree it
/// was built from.
std::string scripts_dir() {
  if (const char* root = std::getenv("FLOE_SOURCE_DIR")) return std::string(root) + "/scripts";
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  fs::path installed = exe.parent_path().parent_path() / "share" / "floe" / "scripts";
  if (!ec && fs::exists(installed / "plot_study.py")) return installed.string();
  return std::string(FLOE_SOURCE_ROOT) + "/scripts";
}

[[noreturn]] void fail(const std::string& file, const YAML::Node& n, const std::string& key,
                       const std::string& why) {
  throw SceneError(file, n.Mark().line >= 0 ? n.Mark().line + 1 : 0, key, why);
}

std::vector<std::string> text_list(const std::string& file, const YAML::Node& n,
                                   const std::string& key) {
  if (!n.IsSequence() || n.size() == 0) fail(file, n, key, "expected a list of values");
  std::vector<std::string> out;
  for (const YAML::Node& v : n) {
    if (!v.IsScalar()) fail(file, v, key, "expected plain values");
    out.push_back(v.Scalar());
  }
  return out;
}

double norm(const std::array<double, 3>& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/// What one point measured; `front` is its front position at every frame.
struct PointResult {
  bool failed = false;  // the run stopped with an error (printed); no metrics
  long long particles = 0, steps = 0;
  double ms = 0, h = 0;
  std::map<std::string, double> metric;
  std::vector<double> front;
};

PointResult run_point(const StudySpec& spec, const std::vector<std::string>& sets, MPI_Comm comm,
                      const Exec& ex) {
  Scene scene = load_scene(spec.scene, sets);
  Simulation sim = make_simulation(scene, comm, ex);
  PointResult r;
  r.h = scene.h;
  Totals t0 = measure(sim);
  double e0 = mechanical_energy(sim);
  double l0 = norm(angular_momentum(sim));
  double rigid = 0, inside = 0;
  RunOptions opt;
  opt.write = false;
  opt.quiet = true;
  const double fps = scene.time.fps;
  opt.after_step = [&](Simulation& s) {
    double f = s.time * fps;
    if (std::fabs(f - std::round(f)) > 1e-6) return;  // sampled at frame ends
    r.front.push_back(front_position(s));
    if (s.bodies.empty()) return;
    RigidState st = rigid_state(s, 0.5);
    for (double e : st.rms_cells) rigid = std::max(rigid, e);
    for (long long n : st.fluid_inside) inside = std::max(inside, double(n));
  };
  RunSummary sum = run(sim, opt);
  Totals t1 = measure(sim);
  r.particles = t0.particles;
  r.steps = sum.steps;
  r.ms = sum.steps ? 1e3 * sum.wall_seconds / sum.steps : 0.0;
  // FLIP keeps its particles; what drifts is how much room they fill.
  r.metric["volume_drift"] = std::fabs(t1.filled_volume / t0.filled_volume - 1);
  r.metric["hydrostatic_error"] = hydrostatic_error(sim);
  // Measured only where there is a rigid body; elsewhere not a number, not 0.
  bool has_rigid = false;
  for (const Body& b : sim.bodies)
    has_rigid = has_rigid || (scene.materials[b.material].solid && b.mode == MatchMode::rigid);
  r.metric["rigid_error"] = has_rigid ? rigid : NAN;
  r.metric["penetration"] = has_rigid ? inside : NAN;
  r.metric["energy_drift"] = e0 > 0 ? std::fabs(mechanical_energy(sim) / e0 - 1) : 0.0;
  // What a closed system keeps: its angular momentum about its centre of mass.
  r.metric["spin_loss"] = l0 > 0 ? std::fabs(norm(angular_momentum(sim)) / l0 - 1) : NAN;
  return r;
}

/// The finest point: smallest cell, then most particles (the reference of front_error).
size_t finest(const std::vector<PointResult>& r) {
  size_t best = 0;
  while (best + 1 < r.size() && r[best].failed) ++best;
  for (size_t i = best + 1; i < r.size(); ++i)
    if (!r[i].failed &&
        (r[i].h < r[best].h || (r[i].h == r[best].h && r[i].particles > r[best].particles)))
      best = i;
  return best;
}

void front_errors(std::vector<PointResult>& r, double length) {
  const std::vector<double>& ref = r[finest(r)].front;
  for (PointResult& p : r) {
    if (p.failed) continue;
    double s = 0;
    size_t n = std::min(ref.size(), p.front.size());
    for (size_t k = 0; k < n; ++k) s += (p.front[k] - ref[k]) * (p.front[k] - ref[k]);
    p.metric["front_error"] = n ? std::sqrt(s / n) / length : 0.0;
  }
}

/// One row of numbers per point, packed for the gather to rank 0.
std::vector<double> pack(const PointResult& r, size_t frames) {
  std::vector<double> v = {double(r.failed), double(r.particles), double(r.steps), r.ms, r.h};
  for (const std::string& m : study_metrics()) v.push_back(r.metric.count(m) ? r.metric.at(m) : 0);
  for (size_t k = 0; k < frames; ++k) v.push_back(k < r.front.size() ? r.front[k] : 0.0);
  return v;
}

PointResult unpack(const double* v, size_t frames) {
  PointResult r;
  r.failed = v[0] != 0;
  r.particles = (long long)v[1], r.steps = (long long)v[2], r.ms = v[3], r.h = v[4];
  size_t at = 5;
  for (const std::string& m : study_metrics()) r.metric[m] = v[at++];
  r.front.assign(v + at, v + at + frames);
  return r;
}

void write_tables(const StudySpec& spec, const std::vector<std::vector<std::string>>& points,
                  const std::vector<PointResult>& res, const std::string& out) {
  std::ostringstream csv, md;
  csv << "point";
  md << "| point";
  for (auto& k : spec.knobs) csv << ',' << k.first, md << " | " << k.first;
  csv << ",status,particles,steps,ms_per_step";
  md << " | status | particles | ms/step";
  for (const std::string& m : spec.metrics) csv << ',' << m, md << " | " << m;
  csv << '\n';
  md << " |\n|";
  for (size_t c = 0; c < spec.knobs.size() + 4 + spec.metrics.size(); ++c) md << "---|";
  md << '\n';
  for (size_t p = 0; p < res.size(); ++p) {
    csv << p;
    md << "| " << p;
    for (auto& k : spec.knobs) {
      std::string value = k.second.front();
      for (const std::string& s : points[p])
        if (s.rfind(k.first + "=", 0) == 0) value = s.substr(k.first.size() + 1);
      csv << ',' << value, md << " | " << value;
    }
    char ms[32];
    std::snprintf(ms, sizeof ms, "%.3f", res[p].ms);
    const char* status = res[p].failed ? "failed" : "ok";
    csv << ',' << status << ',' << res[p].particles << ',' << res[p].steps << ',' << ms;
    md << " | " << status << " | " << res[p].particles << " | " << ms;
    for (const std::string& m : spec.metrics) {
      char v[32];
      std::snprintf(v, sizeof v, "%.4g",
                    res[p].failed ? NAN : res[p].metric.at(m));  // nan: not taken
      csv << ',' << v, md << " | " << v;
    }
    csv << '\n';
    md << " |\n";
  }
  fs::create_directories(out);
  write_file_atomically(out + "/study.csv", csv.str());
  write_file_atomically(out + "/study.md", "# Study " + spec.file + "\n\nScene: " + spec.scene +
                                               ". Errors against the analytic answer, front_error "
                                               "against the finest point.\n\n" +
                                               md.str());
}

}  // namespace

StudySpec load_study(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw SceneError(path, 0, "(file)", "cannot open the study file");
  } catch (const YAML::ParserException& e) {
    throw SceneError(path, e.mark.line + 1, "(syntax)", e.msg);
  }
  StudySpec s;
  s.file = path;
  if (!root.IsMap()) fail(path, root, "(top)", "a study is a map");
  std::set<std::string> allowed = {"scene",   "set",     "sweep",
                                   "combine", "metrics", "ranks_per_point"};
  for (auto it = root.begin(); it != root.end(); ++it)
    if (!it->first.IsScalar() || !allowed.count(it->first.Scalar()))
      fail(path, it->first, it->first.IsScalar() ? it->first.Scalar() : "(top)",
           "unknown key (allowed: combine, metrics, ranks_per_point, scene, set, sweep)");
  if (!root["scene"] || !root["scene"].IsScalar()) fail(path, root, "scene", "missing scene file");
  s.scene = (fs::path(path).parent_path() / root["scene"].Scalar()).lexically_normal().string();
  if (root["set"]) s.sets = text_list(path, root["set"], "set");
  if (!root["sweep"] || !root["sweep"].IsMap() || root["sweep"].size() == 0)
    fail(path, root, "sweep", "expected a map of scene keys to lists of values");
  for (auto it = root["sweep"].begin(); it != root["sweep"].end(); ++it) {
    std::string key = it->first.IsScalar() ? it->first.Scalar() : "";
    if (key.empty()) fail(path, it->first, "sweep", "a knob is a scene key");
    s.knobs.push_back({key, text_list(path, it->second, "sweep." + key)});
  }
  if (root["combine"]) {
    std::string c = root["combine"].Scalar();
    if (c != "product" && c != "one_at_a_time")
      fail(path, root["combine"], "combine", "expected product or one_at_a_time");
    s.product = c == "product";
  }
  s.metrics = root["metrics"] ? text_list(path, root["metrics"], "metrics") : study_metrics();
  for (const std::string& m : s.metrics)
    if (std::find(study_metrics().begin(), study_metrics().end(), m) == study_metrics().end())
      fail(path, root["metrics"], "metrics", "unknown metric '" + m + "'");
  if (root["ranks_per_point"]) s.ranks_per_point = root["ranks_per_point"].as<int>(1);
  if (s.ranks_per_point < 1) fail(path, root["ranks_per_point"], "ranks_per_point", "must be >= 1");
  // Every point's scene must parse: errors now, not after hours of runs.
  for (const auto& p : study_points(s)) load_scene(s.scene, p);
  return s;
}

std::vector<std::vector<std::string>> study_points(const StudySpec& spec) {
  std::vector<std::string> base = spec.sets;
  for (auto& k : spec.knobs) base.push_back(k.first + "=" + k.second.front());
  std::vector<std::vector<std::string>> pts = {base};
  for (size_t i = 0; i < spec.knobs.size(); ++i) {
    const auto& k = spec.knobs[i];
    // product: every point so far with each other value; else the base with it.
    std::vector<std::vector<std::string>> from = spec.product ? pts : decltype(pts){base};
    for (size_t v = 1; v < k.second.size(); ++v)
      for (auto p : from) {
        p[spec.sets.size() + i] = k.first + "=" + k.second[v];
        pts.push_back(p);
      }
  }
  return pts;
}

std::string run_study(const StudySpec& spec, const std::string& out, MPI_Comm comm,
                      const std::string& backend) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  std::vector<std::vector<std::string>> points = study_points(spec);
  int per = std::min(spec.ranks_per_point, size), groups = std::max(1, size / per);
  int group = std::min(rank / per, groups - 1);
  MPI_Comm gc;
  MPI_Comm_split(comm, group, rank, &gc);
  int grank = 0;
  MPI_Comm_rank(gc, &grank);
  Exec ex = make_exec(backend, rank);
  Scene first = load_scene(spec.scene, points[0]);
  size_t frames = size_t(first.time.frames);
  size_t width = 5 + study_metrics().size() + frames;
  std::vector<double> mine(points.size() * width, 0.0), all(mine.size());
  for (size_t p = 0; p < points.size(); ++p) {
    if (int(p % groups) != group) continue;
    PointResult r;
    try {
      r = run_point(spec, points[p], gc, ex);
    } catch (const std::exception& e) {
      // A point that blows up is a result too: recorded, and the study goes on.
      r.failed = true;
      r.h = load_scene(spec.scene, points[p]).h;
      if (grank == 0) std::fprintf(stderr, "study: point %zu failed: %s\n", p + 1, e.what());
    }
    if (grank == 0) {
      std::vector<double> v = pack(r, frames);
      std::copy(v.begin(), v.end(), mine.begin() + p * width);
    }
    if (rank == 0 || grank == 0)
      std::printf("study: point %zu of %zu done, %.2f ms/step\n", p + 1, points.size(), r.ms);
  }
  MPI_Comm_free(&gc);
  MPI_Reduce(mine.data(), all.data(), int(all.size()), MPI_DOUBLE, MPI_SUM, 0, comm);
  std::string csv = out + "/study.csv";
  if (rank == 0) {
    std::vector<PointResult> res;
    for (size_t p = 0; p < points.size(); ++p) res.push_back(unpack(&all[p * width], frames));
    front_errors(res, first.size[0]);
    write_tables(spec, points, res, out);
    // Plots: one PNG per metric, when python3 has matplotlib.
    std::string script = scripts_dir() + "/plot_study.py";
    // Debian's python3 (where apt puts matplotlib) before whatever is first on PATH.
    const char* py = std::getenv("FLOE_PYTHON");
    std::string python =
        py ? py : (fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3");
    std::string cmd = python + " '" + script + "' '" + out + "' > '" + out + "/plot.log' 2>&1";
    if (std::system(cmd.c_str()) != 0)
      std::printf("study: no plots (see %s/plot.log; python3 with matplotlib draws them)\n",
                  out.c_str());
  }
  MPI_Barrier(comm);
  return csv;
}

}  // namespace floe
