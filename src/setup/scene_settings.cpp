// The scene file's settings: time, flip, the solvers, heat, output, probes.
#include "setup/scene_reader.hpp"

namespace floe::scene_file {

void read_time(const Reader& r, Scene& s) {
  r.allow({"frames", "fps", "cfl", "max_dt", "dt", "source_share"});
  s.time.frames = r["frames"].integer(1, 10000000);
  s.time.fps = r["fps"].positive();
  if (r.has("cfl")) s.time.cfl = r["cfl"].positive();
  if (r.has("max_dt")) s.time.max_dt = r["max_dt"].positive();
  if (r.has("dt")) s.time.fixed_dt = r["dt"].positive();
  if (r.has("source_share")) {
    s.time.source_share = r["source_share"].number(0, 1);
    if (!(s.time.source_share > 0)) r["source_share"].fail("must be above 0 (at most 1)");
  }
}

void read_flip(const Reader& r, Scene& s) {
  r.allow({"transfer", "move", "ratio", "particles_per_cell", "jitter", "seed", "volume_correction",
           "density_projection", "predict_pressure", "consistent_increment"});
  if (r.has("transfer")) {
    const Transfer transfers[] = {Transfer::automatic, Transfer::apic, Transfer::flip};
    s.flip.transfer = transfers[choice(r["transfer"], {"auto", "apic", "flip"}, "transfer")];
  }
  if (r.has("move")) {
    const Move moves[] = {Move::automatic, Move::rk2, Move::euler};
    s.flip.move = moves[choice(r["move"], {"auto", "rk2", "euler"}, "move")];
  }
  if (r.has("ratio")) s.flip.ratio = r["ratio"].number(0, 1);
  if (r.has("particles_per_cell")) {
    int n = r["particles_per_cell"].integer(1, 64);
    int k = int(std::lround(std::cbrt(double(n))));
    if (k * k * k != n) r["particles_per_cell"].fail("must be a cube (1, 8, 27, 64)");
    s.flip.particles_per_cell = n;
  }
  if (r.has("jitter")) s.flip.jitter = r["jitter"].number(0, 1);
  if (r.has("volume_correction"))
    r["volume_correction"].fail(
        "is gone: flip.density_projection (on by default) keeps the liquid's volume by moving "
        "its particles, and measured better on every scene (runs/bench/NOTES.md); remove the key");
  if (r.has("density_projection"))
    s.flip.density_projection = r["density_projection"].number(0, 1);
  if (r.has("predict_pressure")) s.flip.predict_pressure = r["predict_pressure"].boolean();
  if (r.has("consistent_increment"))
    s.flip.consistent_increment = r["consistent_increment"].boolean();
  if (r.has("seed")) s.flip.seed = unsigned(r["seed"].integer(0, 1 << 30));
}

void read_solver(const Reader& r, SolverSettings& out, bool pressure = false) {
  std::vector<std::string> keys{"solver", "rtol", "max_iterations"};
  if (pressure) keys.push_back("gather_cells");  // mgpcg across ranks
  r.allow(keys);
  if (r.has("solver")) {
    out.solver = r["solver"].text();
    const std::set<std::string> ok{"gamg", "hypre", "jacobi", "mgpcg"};
    if (!ok.count(out.solver))
      r["solver"].fail("unknown solver '" + out.solver + "' (gamg, hypre, jacobi, mgpcg)");
  }
  if (r.has("rtol")) out.rtol = r["rtol"].number(1e-14, 0.5);
  if (r.has("max_iterations")) out.max_iterations = r["max_iterations"].integer(1, 100000);
  if (r.has("gather_cells")) out.gather_cells = r["gather_cells"].integer(1, 1 << 24);
}

void read_heat(const Reader& r, Scene& s) {
  r.allow({"sources", "solver"});
  if (r.has("sources")) {
    Reader src = r["sources"];
    for (size_t i = 0; i < src.size(); ++i) {
      HeatSource h;
      h.shape = read_shape(src.at(i), {"temperature"});
      h.temperature = src.at(i)["temperature"].number();
      s.heat.sources.push_back(h);
    }
  }
  if (r.has("solver")) {
    read_solver(r["solver"], s.heat.solver);
    if (s.heat.solver.solver == "mgpcg")
      r["solver"]["solver"].fail("the heat solve runs on PETSc: gamg, hypre or jacobi");
  }
}

void read_pressure(const Reader& r, Scene& s) {
  read_solver(r, s.pressure, true);
}

/// The grid fields a frame can hold (output.fields).
const std::vector<std::string>& field_names() {
  static const std::vector<std::string> names{"pressure", "velocity", "fraction", "temperature"};
  return names;
}

void read_output(const Reader& r, Scene& s) {
  r.allow({"directory", "every", "checkpoint_every", "checkpoint_minutes", "checkpoint_keep",
           "fields", "background"});
  if (r.has("background")) s.output.background = r["background"].boolean();
  if (r.has("fields")) {
    Reader f = r["fields"];
    for (size_t i = 0; i < f.size(); ++i) {
      std::string name = f.at(i).text();
      const auto& ok = field_names();
      if (std::find(ok.begin(), ok.end(), name) == ok.end()) {
        std::string list;
        for (const std::string& n : ok) list += (list.empty() ? "" : ", ") + n;
        f.at(i).fail("unknown field '" + name + "' (" + list + ")");
      }
      if (name == "temperature" && !s.heat.on)
        f.at(i).fail("the scene has no heat (no material diffuses heat, no heat source)");
      if (std::find(s.output.fields.begin(), s.output.fields.end(), name) != s.output.fields.end())
        f.at(i).fail("'" + name + "' is listed twice");
      s.output.fields.push_back(name);
    }
  }
  if (r.has("directory")) s.output.directory = r["directory"].text();
  if (r.has("every")) s.output.every = r["every"].integer(1, 1000000);
  if (r.has("checkpoint_every"))
    s.output.checkpoint_every = r["checkpoint_every"].integer(0, 1000000);
  if (r.has("checkpoint_minutes"))
    s.output.checkpoint_minutes = r["checkpoint_minutes"].number(0, 1e6);
  if (r.has("checkpoint_keep")) s.output.checkpoint_keep = r["checkpoint_keep"].integer(1, 1000);
}

/// probes: a list of {name, at} points and {name, from, to, count} lines, inside the domain.
void read_probes(const Reader& r, Scene& s) {
  for (size_t i = 0; i < r.size(); ++i) {
    Reader p = r.at(i);
    p.allow({"name", "at", "from", "to", "count"});
    ProbeSpec q;
    q.name = p.has("name") ? p["name"].text() : "probe" + std::to_string(i);
    if (q.name.empty() || q.name.find_first_of(", \t\"") != std::string::npos)
      p["name"].fail("a probe's name is a CSV column prefix: no commas, spaces or quotes");
    for (const ProbeSpec& o : s.probes)
      if (o.name == q.name) p["name"].fail("two probes are named '" + q.name + "'");
    bool point = p.has("at"), line = p.has("from") || p.has("to") || p.has("count");
    if (point == line) p.fail("give a probe either at (a point) or from, to and count (a line)");
    auto inside = [&](const char* k) {
      Vec3 x = p[k].vec3();
      for (int a = 0; a < 3; ++a)
        if (!(x[a] >= 0 && x[a] <= s.size[a])) p[k].fail("outside the domain [0, size]");
      return x;
    };
    if (point) {
      q.from = q.to = inside("at");
    } else {
      q.from = inside("from");
      q.to = inside("to");
      q.count = p["count"].integer(2, 100000);
    }
    s.probes.push_back(q);
  }
}

}  // namespace floe::scene_file
