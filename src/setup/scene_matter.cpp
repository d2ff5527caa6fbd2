// The scene file's matter: shapes, materials, fluid blocks, bodies, the air.
#include "setup/scene_reader.hpp"

#include "model/mesh.hpp"

namespace floe::scene_file {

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

Motion read_motion(const Reader& r, const Shape& shape) {
  r.allow({"velocity", "spin", "pivot", "oscillate", "keyframes"});
  Motion m;
  int given = 0;
  for (const char* k : {"velocity", "spin", "oscillate", "keyframes"}) given += r.has(k);
  if (given != 1) r.fail("give exactly one of velocity, spin, oscillate or keyframes");
  if (r.has("pivot") && !r.has("spin")) r["pivot"].fail("only a spin turns about a pivot");
  if (r.has("velocity")) {
    m.kind = Motion::Kind::velocity;
    m.velocity = r["velocity"].vec3(kMostSpeed);
  } else if (r.has("spin")) {
    m.kind = Motion::Kind::spin;
    m.spin = r["spin"].vec3(kMostSpeed);
    m.pivot = r.has("pivot") ? r["pivot"].vec3() : shape.middle();
  } else if (r.has("oscillate")) {
    Reader o = r["oscillate"];
    o.allow({"amplitude", "period"});
    m.kind = Motion::Kind::oscillate;
    m.amplitude = o["amplitude"].vec3(kMostSpeed);
    m.period = o["period"].positive();
  } else {
    Reader k = r["keyframes"];
    m.kind = Motion::Kind::keyframes;
    m.centre = shape.middle();
    for (size_t i = 0; i < k.size(); ++i) {
      Reader e = k.at(i);
      e.allow({"time", "offset", "rotation"});
      Motion::Key key;
      key.time = e["time"].number(0, 1e300);
      if (e.has("offset")) key.offset = e["offset"].vec3();
      if (e.has("rotation")) key.rotation = e["rotation"].vec3();
      if (!m.keys.empty() && !(key.time > m.keys.back().time))
        e["time"].fail("keyframes go forward in time: after " + Reader::fmt(m.keys.back().time) +
                       " s");
      m.keys.push_back(key);
    }
    if (m.keys.empty()) k.fail("expected at least one keyframe");
  }
  return m;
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
    m.constraint =
        kinds[choice(mr["constraint"], {"shape_matching", "macklin", "rigid_fluid"}, "constraint")];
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
    m.conservative_release = choice(mr["release"], {"paper", "conservative"}, "release rule") == 1;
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

template void read_blocks<FluidBlock>(const Reader&, Scene&, bool, std::vector<FluidBlock>&);
template void read_blocks<BodySpec>(const Reader&, Scene&, bool, std::vector<BodySpec>&);

}  // namespace floe::scene_file
