#include "setup/scene_file.hpp"

#include <fstream>
#include <memory>

#include "model/mesh.hpp"
#include "setup/scene_reader.hpp"
#include "setup/seed_lattice.hpp"

namespace floe {

namespace scene_file {

void read_domain(const Reader& r, Scene& s) {
  r.allow({"size", "cell_size", "resolution", "ranks", "balance", "open"});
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
  if (r.has("open")) read_open(r["open"], s);
  if (r.has("ranks")) {
    Reader k = r["ranks"];
    s.ranks_line = k.line();
    if (k.size() != 3) k.fail("expected a list of 3 rank counts");
    for (int a = 0; a < 3; ++a) s.ranks[a] = k.at(a).integer(1, 1 << 20);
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

}  // namespace scene_file

using namespace scene_file;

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
    for (size_t i = 0; i < r["bodies"].size(); ++i)
      check(r["bodies"].at(i), s.bodies[body++].shape);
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
           "pressure", "heat", "output", "air", "probes", "sources", "sinks"});
  read_domain(r["domain"], s);
  if (r.has("gravity")) s.gravity = r["gravity"].vec3();
  read_materials(r["materials"], s);
  if (r.has("air")) read_air(r["air"], s);
  if (r.has("fluids")) read_blocks(r["fluids"], s, false, s.fluids);
  if (r.has("bodies")) read_blocks(r["bodies"], s, true, s.bodies);
  if (r.has("obstacles")) {
    Reader o = r["obstacles"];
    for (size_t i = 0; i < o.size(); ++i) {
      Shape sh = read_shape(o.at(i), {"motion"});
      if (sh.kind != ShapeKind::box && sh.kind != ShapeKind::mesh)
        o.at(i)["shape"].fail("obstacles are boxes or meshes");
      if (sh.kind == ShapeKind::box && o.at(i).has("motion")) {
        // A moving box is the mesh of its six faces: a collider like any mesh.
        sh.mesh = std::make_shared<const TriangleMesh>(box_mesh(sh.lo, sh.hi));
        sh.center = sh.middle();
        sh.kind = ShapeKind::mesh;
      }
      if (sh.kind == ShapeKind::mesh) {
        long long open = open_edges(*sh.mesh);
        if (open > 0)
          o.at(i)["file"].fail("the mesh is not closed: " + std::to_string(open) +
                               " of its edges do not join two triangles (a collider needs an "
                               "inside)");
        Collider c{sh, {}};
        if (o.at(i).has("motion")) {
          if (s.air >= 0)
            o.at(i)["motion"].fail("a moving obstacle takes a free surface: not with an air phase");
          c.motion = read_motion(o.at(i)["motion"], sh);
        }
        s.colliders.push_back(c);
        continue;
      }
      s.obstacles.push_back(sh);
    }
  }
  check_open_faces(r["domain"], s);
  if (r.has("sources")) read_sources(r["sources"], s);
  if (r.has("sinks")) read_sinks(r["sinks"], s);
  if (s.fluids.empty() && s.bodies.empty() && s.sources.empty())
    r.fail("the scene has no fluids, no bodies and no sources");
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
