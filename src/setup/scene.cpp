// Scene parsing (yaml-cpp). A Reader walks the tree with the key path it is at,
// so every error can name file, line and key; each map's keys are checked
// against the ones that place allows.
#include "floe/scene.hpp"
#include "floe/seed_lattice.hpp"

#include "floe/mesh.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <type_traits>
#include <sstream>

namespace floe {

SceneError::SceneError(const std::string& f, int l, const std::string& k, const std::string& m)
    : std::runtime_error(f + ":" + std::to_string(l) + ": " + k + ": " + m),
      file(f),
      key(k),
      line(l) {}

int Scene::material_index(const std::string& name) const {
  for (size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == name) return int(i);
  return -1;
}

bool Shape::contains(const Vec3& p) const {
  switch (kind) {
    case ShapeKind::box:
      return p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1] && p[2] >= lo[2] &&
             p[2] <= hi[2];
    case ShapeKind::sphere: {
      double d2 = 0;
      for (int a = 0; a < 3; ++a) d2 += (p[a] - center[a]) * (p[a] - center[a]);
      return d2 <= radius * radius;
    }
    case ShapeKind::cylinder: {
      double d2 = 0;
      for (int a = 0; a < 3; ++a)
        if (a != axis) d2 += (p[a] - center[a]) * (p[a] - center[a]);
      return d2 <= radius * radius && d2 >= inner_radius * inner_radius &&
             std::abs(p[axis] - center[axis]) <= 0.5 * height;
    }
    case ShapeKind::mesh:
      return mesh->contains(p);
  }
  return false;
}

Vec3 Shape::middle() const {
  if (kind != ShapeKind::box) return center;
  return {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
}

namespace {

/// The largest velocity component (m/s) or spin (rad/s) a scene may give: far past
/// any liquid or solid a scene models, where 1e39 would overflow the particles'
/// single precision and leave the CFL step no length.
constexpr double kMostSpeed = 1e5;

/// Key paths whose values came from --set, so their errors point there.
using Overridden = std::set<std::string>;

/// A node with the file and key path it was found at.
class Reader {
 public:
  Reader(YAML::Node n, std::string file, std::string key, const Overridden* set = nullptr)
      : node_(n), file_(std::move(file)), key_(std::move(key)), set_(set) {}

  int line() const { return node_.Mark().line >= 0 ? node_.Mark().line + 1 : 0; }
  [[noreturn]] void fail(const std::string& msg) const {
    if (set_ && set_->count(key_)) throw SceneError(file_, 0, "--set " + key_, msg);
    throw SceneError(file_, line(), key_, msg);
  }
  bool has(const std::string& k) const { return node_.IsMap() && node_[k]; }
  /// The text of a map key; a key that is not plain text (a list, a map) is an error.
  std::string key_name(const YAML::Node& k) const {
    if (!k.IsScalar())
      throw SceneError(file_, k.Mark().line + 1, key_.empty() ? "(top)" : key_,
                       "a key must be a plain name");
    return k.Scalar();
  }
  const std::string& key() const { return key_; }
  const std::string& file() const { return file_; }
  const YAML::Node& node() const { return node_; }

  Reader operator[](const std::string& k) const {
    if (!node_.IsMap()) fail("expected a map");
    if (!node_[k]) fail("missing key '" + k + "'");
    return Reader(node_[k], file_, key_.empty() ? k : key_ + "." + k, set_);
  }
  Reader at(size_t i) const {
    return Reader(node_[i], file_, key_ + "[" + std::to_string(i) + "]", set_);
  }
  size_t size() const {
    if (!node_.IsSequence()) fail("expected a list");
    return node_.size();
  }
  /// Every key of this map must be one of `allowed`.
  void allow(const std::vector<std::string>& allowed) const {
    if (!node_.IsMap()) fail("expected a map");
    std::set<std::string> ok(allowed.begin(), allowed.end());
    std::map<std::string, int> seen;  // key -> its line (yaml-cpp keeps one of two silently)
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      std::string k = key_name(it->first);
      int line = it->first.Mark().line + 1;
      if (seen.count(k))
        throw SceneError(file_, line, key_.empty() ? k : key_ + "." + k,
                         "given twice (first on line " + std::to_string(seen[k]) + ")");
      seen[k] = line;
      if (!ok.count(k)) {
        std::string list;
        for (auto& a : ok) list += (list.empty() ? "" : ", ") + a;
        throw SceneError(file_, it->first.Mark().line + 1, key_.empty() ? k : key_ + "." + k,
                         "unknown key (allowed here: " + list + ")");
      }
    }
  }
  template <class T>
  T as(const char* what) const {
    try {
      return node_.as<T>();
    } catch (const YAML::Exception&) {
      fail(std::string("expected ") + what);
    }
  }
  double number() const {
    double v = as<double>("a number");
    if (!std::isfinite(v)) fail("must be finite");
    return v;
  }
  double number(double lo, double hi) const {
    double v = number();
    if (v < lo || v > hi) fail("must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(v));
    return v;
  }
  double positive() const {
    double v = number();
    if (!(v > 0)) fail("must be positive, got " + fmt(v));
    return v;
  }
  int integer(int lo, int hi) const {
    int v = as<int>("an integer");
    if (v < lo || v > hi)
      fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  Vec3 vec3() const {
    if (!node_.IsSequence() || node_.size() != 3) fail("expected a list of 3 numbers");
    return {at(0).number(), at(1).number(), at(2).number()};
  }
  /// Three numbers of magnitude at most `most` each (a velocity, a spin).
  Vec3 vec3(double most) const {
    if (!node_.IsSequence() || node_.size() != 3) fail("expected a list of 3 numbers");
    return {at(0).number(-most, most), at(1).number(-most, most), at(2).number(-most, most)};
  }
  std::string text() const { return as<std::string>("a string"); }
  bool boolean() const { return as<bool>("true or false"); }

  static std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

 private:
  YAML::Node node_;
  std::string file_, key_;
  const Overridden* set_;
};

/// A shape; `extra` are the keys its section allows beside the shape's own.
Shape read_shape(const Reader& r, const std::vector<std::string>& extra) {
  auto allow = [&](std::vector<std::string> keys) {
    keys.insert(keys.end(), extra.begin(), extra.end());
    r.allow(keys);
  };
  Shape s;
  std::string kind = r["shape"].text();
  if (kind == "box") {
    allow({"shape", "min", "max"});
    s.kind = ShapeKind::box;
    s.lo = r["min"].vec3();
    s.hi = r["max"].vec3();
    for (int a = 0; a < 3; ++a)
      if (!(s.hi[a] > s.lo[a])) r["max"].fail("each component must exceed min's");
  } else if (kind == "sphere") {
    allow({"shape", "center", "radius"});
    s.kind = ShapeKind::sphere;
    s.center = r["center"].vec3();
    s.radius = r["radius"].positive();
  } else if (kind == "cylinder") {
    allow({"shape", "center", "radius", "height", "axis", "inner_radius"});
    s.kind = ShapeKind::cylinder;
    s.center = r["center"].vec3();
    s.radius = r["radius"].positive();
    s.height = r["height"].positive();
    if (r.has("inner_radius")) {
      s.inner_radius = r["inner_radius"].number(0, s.radius);
      if (!(s.inner_radius < s.radius)) r["inner_radius"].fail("must be below radius (a tube)");
    }
    if (r.has("axis")) {
      std::string ax = r["axis"].text();
      if (ax != "x" && ax != "y" && ax != "z") r["axis"].fail("must be x, y or z");
      s.axis = ax[0] - 'x';
    }
  } else if (kind == "mesh") {
    allow({"shape", "file", "center", "size"});
    s.kind = ShapeKind::mesh;
    std::string file = r["file"].text();
    std::string dir = r.file().substr(0, r.file().find_last_of('/') + 1);
    std::string path = file.empty() || file[0] == '/' ? file : dir + file;
    TriangleMesh m;
    try {
      m = read_mesh(path);
    } catch (const std::runtime_error& e) {
      r["file"].fail(e.what());
    }
    s.center = r["center"].vec3();
    s.height = r["size"].positive();
    m.place(s.center, s.height);
    for (int a = 0; a < 3; ++a) s.lo[a] = m.lo[a], s.hi[a] = m.hi[a];
    s.mesh = std::make_shared<const TriangleMesh>(std::move(m));
  } else {
    r["shape"].fail("unknown shape '" + kind + "' (expected box, sphere, cylinder or mesh)");
  }
  return s;
}

void read_domain(const Reader& r, Scene& s) {
  r.allow({"size", "cell_size", "resolution", "ranks", "balance"});
  s.domain_line = r.line();
  s.size = r["size"].vec3();
  for (int a = 0; a < 3; ++a)
    if (!(s.size[a] > 0)) r["size"].fail("the domain is empty: every side must be positive");
  if (r.has("cell_size") == r.has("resolution"))
    r.fail("give exactly one of cell_size or resolution");
  if (r.has("cell_size")) {
    s.h = r["cell_size"].positive();
  } else {
    s.h = s.size[0] / r["resolution"].integer(1, 1 << 16);
  }
  for (int a = 0; a < 3; ++a) {
    double n = s.size[a] / s.h;
    s.cells[a] = int(std::lround(n));
    if (s.cells[a] < 1 || std::abs(n - s.cells[a]) > 1e-6 * n)
      r.fail("size must be a whole number (>= 1) of cells on every axis");
  }
  if (r.has("balance")) {
    Reader b = r["balance"];
    b.allow({"start", "every", "above"});
    if (b.has("start")) s.balance.start = b["start"].boolean();
    if (b.has("every")) s.balance.every = b["every"].integer(0, 1 << 20);
    if (b.has("above")) s.balance.above = b["above"].number(1, 1e6);
  }
  if (r.has("ranks")) {
    Reader k = r["ranks"];
    s.ranks_line = k.line();
    if (k.size() != 3) k.fail("expected a list of 3 rank counts");
    for (int a = 0; a < 3; ++a) s.ranks[a] = k.at(a).integer(1, 1 << 20);
  }
}

/// The value of an enumerated key: the index of its text among \p names.
int choice(const Reader& r, const std::vector<std::string>& names, const std::string& what) {
  std::string t = r.text();
  for (size_t i = 0; i < names.size(); ++i)
    if (t == names[i]) return int(i);
  std::string list;
  for (size_t i = 0; i < names.size(); ++i)
    list += (i ? (i + 1 == names.size() ? " or " : ", ") : "") + names[i];
  r.fail("unknown " + what + " '" + t + "' (" + list + ")");
}

/// Which keys a material takes follows from what it is: solids (with a mode) and
/// immiscible liquids are shape-matched; only solids collide; only immiscible liquids
/// are released (Sec. 6).
void check_material_keys(const Reader& mr, const Material& m) {
  for (const char* k : {"constraint", "damping", "bounce", "shrink"})
    if (mr.has(k) && !m.solid) mr[k].fail("only solid materials (with a mode) take this key");
  for (const char* k : {"alpha", "beta", "buoyancy"})
    if (mr.has(k) && !m.matched())
      mr[k].fail("only solids (with a mode) and immiscible liquids take this key");
  for (const char* k : {"release_distance", "release"})
    if (mr.has(k) && !m.immiscible) mr[k].fail("only immiscible liquids take this key");
  if (mr.has("melting_point") != mr.has("melts_into"))
    mr.fail("a melting solid needs both melting_point and melts_into");
  if (mr.has("melting_point") && !m.solid)
    mr["melting_point"].fail("only solid materials (with a mode) melt");
}

Material read_material(const Reader& mr, const std::string& name) {
  Material m;
  m.name = name;
  mr.allow({"density", "mode", "constraint", "alpha", "beta", "damping", "bounce", "shrink",
            "buoyancy", "diffusivity", "melting_point", "melts_into", "immiscible",
            "release_distance", "release"});
  m.density = mr["density"].positive();
  if (m.name == "air") mr.fail("'air' is the air phase's name; give it under the key air");
  if (mr.has("diffusivity")) m.diffusivity = mr["diffusivity"].number(0, 1e3);
  if (mr.has("immiscible")) m.immiscible = mr["immiscible"].boolean();
  if (mr.has("mode")) {
    if (m.immiscible) mr["mode"].fail("an immiscible liquid is matched linearly (Sec. 6)");
    m.solid = true;
    const MatchMode modes[] = {MatchMode::rigid, MatchMode::linear, MatchMode::quadratic};
    m.mode = modes[choice(mr["mode"], {"rigid", "linear", "quadratic"}, "mode")];
  }
  if (m.immiscible) {  // Sec. 6: soft (alpha 0.05) and mostly linear (beta 0.8)
    m.mode = MatchMode::linear;
    m.alpha = 0.05;
    m.beta = 0.8;
  }
  if (mr.has("constraint")) {
    const Constraint kinds[] = {Constraint::shape_matching, Constraint::macklin,
                                Constraint::rigid_fluid};
    m.constraint = kinds[choice(mr["constraint"], {"shape_matching", "macklin", "rigid_fluid"},
                                "constraint")];
  }
  check_material_keys(mr, m);
  if (mr.has("alpha")) m.alpha = mr["alpha"].number(0, 1);
  if (mr.has("beta")) m.beta = mr["beta"].number(0, 1);
  if (mr.has("damping")) m.damping = mr["damping"].number(0, 1);
  if (mr.has("bounce")) m.bounce = mr["bounce"].number(0, 1);
  if (mr.has("shrink")) m.shrink = mr["shrink"].number(0, 1);
  if (mr.has("buoyancy")) m.buoyancy = mr["buoyancy"].number(0, 1);
  if (mr.has("release_distance")) m.release_distance = mr["release_distance"].number(1, 3);
  if (mr.has("release"))
    m.conservative_release =
        choice(mr["release"], {"paper", "conservative"}, "release rule") == 1;
  if (mr.has("melting_point")) {
    m.melts = true;
    m.melting_point = mr["melting_point"].number();
  }
  return m;
}

/// melts_into names a fluid material, which may come later in the map.
void link_melting(const Reader& r, Scene& s) {
  for (auto it = r.node().begin(); it != r.node().end(); ++it) {
    std::string name = r.key_name(it->first);
    Reader mr = r[name];
    if (!mr.has("melts_into")) continue;
    Material& m = s.materials[s.material_index(name)];
    std::string into = mr["melts_into"].text();
    m.melts_into = s.material_index(into);
    if (m.melts_into < 0) mr["melts_into"].fail("no material named '" + into + "'");
    if (s.materials[m.melts_into].solid)
      mr["melts_into"].fail("a solid melts into a fluid material");
    // A particle's mass follows its material's density: equal densities keep
    // the mass of what melts.
    if (s.materials[m.melts_into].density != m.density)
      mr["melts_into"].fail("'" + into + "' must have the density of the melting solid (" +
                            Reader::fmt(m.density) + " kg/m^3), so melting keeps the mass");
  }
}

void read_materials(const Reader& r, Scene& s) {
  if (!r.node().IsMap() || r.node().size() == 0) r.fail("expected a map of named materials");
  for (auto it = r.node().begin(); it != r.node().end(); ++it) {
    std::string name = r.key_name(it->first);
    s.materials.push_back(read_material(r[name], name));
  }
  if (s.materials.size() > 32) r.fail("at most 32 materials");
  link_melting(r, s);
}

/// Shapes with a material and a velocity: fluid blocks, or bodies (solid materials).
/// A fluid block of an immiscible liquid is a body too (Sec. 6); it goes to s.bodies.
template <class Block>
void read_blocks(const Reader& r, Scene& s, bool solid, std::vector<Block>& out) {
  for (size_t i = 0; i < r.size(); ++i) {
    Reader f = r.at(i);
    Block b;
    std::vector<std::string> extra{"material", "velocity", "spin", "temperature"};
    if (solid) extra.push_back("clamp");
    b.shape = read_shape(f, extra);
    std::string name = f["material"].text();
    b.material = s.material_index(name);
    if (b.material < 0) f["material"].fail("no material named '" + name + "'");
    const Material& m = s.materials[b.material];
    if (m.air) f["material"].fail("air is not placed: it fills whatever the scene leaves empty");
    if (m.solid != solid)
      f["material"].fail(solid ? "a body needs a solid material (one with a mode)"
                               : "fluids take fluid materials; put solids under bodies");
    if (f.has("velocity")) b.velocity = f["velocity"].vec3(kMostSpeed);
    if (f.has("spin")) b.spin = f["spin"].vec3(kMostSpeed);
    if (f.has("temperature")) b.temperature = f["temperature"].number();
    if constexpr (std::is_same_v<Block, BodySpec>) {
      if (f.has("clamp")) {
        Reader c = f["clamp"];
        c.allow({"min", "max"});
        b.clamped = true;
        b.clamp_lo = c["min"].vec3();
        b.clamp_hi = c["max"].vec3();
      }
    }
    if constexpr (std::is_same_v<Block, FluidBlock>) {
      if (m.immiscible) {
        s.bodies.push_back(BodySpec{b.shape, b.material, b.velocity, b.temperature});
        continue;
      }
    }
    out.push_back(b);
  }
}

/// The air phase (MultiFLIP): a material named air, seeded wherever nothing else is.
void read_air(const Reader& r, Scene& s) {
  r.allow({"density", "bubbles"});
  Material m;
  m.name = "air";
  m.air = true;
  m.density = r.has("density") ? r["density"].positive() : 1.2;
  if (s.materials.size() >= 32) r.fail("at most 32 materials, air included");
  s.air = int(s.materials.size());
  s.materials.push_back(m);
  if (r.has("bubbles")) {
    Reader b = r["bubbles"];
    for (size_t i = 0; i < b.size(); ++i) s.bubbles.push_back(read_shape(b.at(i), {}));
  }
}

void read_time(const Reader& r, Scene& s) {
  r.allow({"frames", "fps", "cfl", "max_dt", "dt"});
  s.time.frames = r["frames"].integer(1, 10000000);
  s.time.fps = r["fps"].positive();
  if (r.has("cfl")) s.time.cfl = r["cfl"].positive();
  if (r.has("max_dt")) s.time.max_dt = r["max_dt"].positive();
  if (r.has("dt")) s.time.fixed_dt = r["dt"].positive();
}

void read_flip(const Reader& r, Scene& s) {
  r.allow({"transfer", "ratio", "particles_per_cell", "jitter", "seed", "volume_correction"});
  if (r.has("transfer")) {
    std::string t = r["transfer"].text();
    if (t != "flip" && t != "apic") r["transfer"].fail("is flip or apic, not '" + t + "'");
    s.flip.apic = t == "apic";
  }
  if (r.has("ratio")) s.flip.ratio = r["ratio"].number(0, 1);
  if (r.has("particles_per_cell")) {
    int n = r["particles_per_cell"].integer(1, 64);
    int k = int(std::lround(std::cbrt(double(n))));
    if (k * k * k != n) r["particles_per_cell"].fail("must be a cube (1, 8, 27, 64)");
    s.flip.particles_per_cell = n;
  }
  if (r.has("jitter")) s.flip.jitter = r["jitter"].number(0, 1);
  if (r.has("volume_correction")) s.flip.volume_correction = r["volume_correction"].number(0, 1);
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

/// Applies one --set key.path=value to the tree; returns the path as Reader spells it.
std::string apply_override(YAML::Node root, const std::string& spec, const std::string& file) {
  auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError(file, 0, "--set " + spec, "expected key.path=value");
  std::string path = spec.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(spec.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw SceneError(file, 0, "--set " + path, std::string("cannot parse value: ") + e.what());
  }
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    YAML::Node next;
    if (cur.IsSequence()) {
      size_t k = std::stoul(parts[i]);
      if (k >= cur.size()) throw SceneError(file, 0, "--set " + path, "index out of range");
      next = cur[k];
    } else {
      if (!cur[parts[i]]) cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = cur[parts[i]];
    }
    chain.push_back(next);
  }
  YAML::Node parent = chain.back();
  if (parent.IsSequence())
    parent[std::stoul(parts.back())] = value;
  else
    parent[parts.back()] = value;
  std::string key;
  for (size_t i = 0; i < parts.size(); ++i) {
    bool index = !parts[i].empty() && parts[i].find_first_not_of("0123456789") == std::string::npos;
    key += index ? "[" + parts[i] + "]" : (i ? "." : "") + parts[i];
  }
  return key;
}

}  // namespace

/// A fluid block or body that would seed no particle (outside the domain, or
/// thinner than the particle spacing) is an error at its own entry. Immiscible
/// fluid blocks went to s.bodies first, in the order of `fluids`.
void check_every_shape_seeds(const Reader& r, const Scene& s) {
  size_t fluid = 0, body = 0;
  auto check = [&](const Reader& entry, const Shape& shape) {
    if (seeds_anything(shape, s)) return;
    std::ostringstream m;
    m << "this shape holds no particle: it lies outside the domain [0, " << s.size[0] << "] x [0, "
      << s.size[1] << "] x [0, " << s.size[2] << "] m, or is thinner than the particle spacing ("
      << s.h / seeds_per_axis(s) << " m)";
    entry.fail(m.str());
  };
  if (r.has("fluids"))
    for (size_t i = 0; i < r["fluids"].size(); ++i) {
      Reader f = r["fluids"].at(i);
      bool immiscible = s.materials[s.material_index(f["material"].text())].immiscible;
      check(f, immiscible ? s.bodies[body++].shape : s.fluids[fluid++].shape);
    }
  if (r.has("bodies"))
    for (size_t i = 0; i < r["bodies"].size(); ++i) check(r["bodies"].at(i), s.bodies[body++].shape);
}

Scene parse_scene(const std::string& text, const std::string& name,
                  const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw SceneError(name, e.mark.line + 1, "(syntax)", e.msg);
  }
  if (!root.IsMap()) throw SceneError(name, 1, "(top)", "a scene is a map of sections");
  Overridden overridden;
  for (auto& o : overrides) overridden.insert(apply_override(root, o, name));

  Scene s;
  s.file = name;
  Reader r(root, name, "", &overridden);
  r.allow({"domain", "gravity", "materials", "fluids", "bodies", "obstacles", "time", "flip",
           "pressure", "heat", "output", "air", "probes"});
  read_domain(r["domain"], s);
  if (r.has("gravity")) s.gravity = r["gravity"].vec3();
  read_materials(r["materials"], s);
  if (r.has("air")) read_air(r["air"], s);
  if (r.has("fluids")) read_blocks(r["fluids"], s, false, s.fluids);
  if (r.has("bodies")) read_blocks(r["bodies"], s, true, s.bodies);
  if (s.fluids.empty() && s.bodies.empty()) r.fail("the scene has no fluids and no bodies");
  if (r.has("obstacles")) {
    Reader o = r["obstacles"];
    for (size_t i = 0; i < o.size(); ++i) {
      Shape sh = read_shape(o.at(i), {});
      if (sh.kind != ShapeKind::box) o.at(i)["shape"].fail("static obstacles are boxes");
      s.obstacles.push_back(sh);
    }
  }
  read_time(r["time"], s);
  if (r.has("flip")) read_flip(r["flip"], s);
  check_every_shape_seeds(r, s);
  if (r.has("pressure")) read_pressure(r["pressure"], s);
  if (r.has("heat")) read_heat(r["heat"], s);
  for (const Material& m : s.materials) s.heat.on = s.heat.on || m.diffusivity > 0 || m.melts;
  s.heat.on = s.heat.on || !s.heat.sources.empty();
  if (r.has("output")) read_output(r["output"], s);
  if (r.has("probes")) read_probes(r["probes"], s);

  std::string all = text;
  for (auto& o : overrides) all += "\n--set " + o;
  std::uint64_t hsh = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : all) hsh = (hsh ^ c) * 1099511628211ull;
  std::ostringstream hx;
  hx << std::hex << hsh;
  s.text_hash = hx.str();
  s.text = all;
  return s;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw SceneError(path, 0, "(file)", "cannot open the scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scene(ss.str(), path, overrides);
}

}  // namespace floe
