// The scene file's inflow and outflow: sources, sinks and the open faces of
// the domain (domain.open).
#include "setup/scene_reader.hpp"
#include "setup/seed_lattice.hpp"

namespace floe::scene_file {

namespace {
/// Whether some cell centre of the domain lies in the shape and out of every
/// obstacle: a source or sink must cover a cell to do anything.
bool covers_a_cell(const Shape& sh, const Scene& s) { return !covered_cells(sh, s, 1).empty(); }

std::string domain_text(const Scene& s) {
  return "the domain [0, " + Reader::fmt(s.size[0]) + "] x [0, " + Reader::fmt(s.size[1]) +
         "] x [0, " + Reader::fmt(s.size[2]) + "] m";
}
}  // namespace

void read_open(const Reader& r, Scene& s) {
  const std::vector<std::string> faces{"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
  for (size_t i = 0; i < r.size(); ++i) {
    int f = choice(r.at(i), faces, "face");
    if (s.open[f]) r.at(i).fail("given twice");
    s.open[f] = true;
  }
}

void read_sources(const Reader& r, Scene& s) {
  for (size_t i = 0; i < r.size(); ++i) {
    Reader f = r.at(i);
    SourceSpec src;
    src.shape = read_shape(f, {"material", "velocity", "rate", "start", "end", "temperature"});
    std::string name = f["material"].text();
    src.material = s.material_index(name);
    if (src.material < 0) f["material"].fail("no material named '" + name + "'");
    const Material& m = s.materials[src.material];
    if (m.air || m.matched())
      f["material"].fail("a source lets in a free liquid: not air, a solid or an immiscible liquid");
    if (f.has("velocity")) src.velocity = f["velocity"].vec3(kMostSpeed);
    if (f.has("rate")) src.rate = f["rate"].positive();
    if (f.has("start")) src.start = f["start"].number(0, 1e300);
    if (f.has("end")) src.end = f["end"].number(0, 1e300);
    if (!(src.end > src.start)) f["end"].fail("must be after start (" + Reader::fmt(src.start) + " s)");
    if (f.has("temperature")) src.temperature = f["temperature"].number();
    if (!covers_a_cell(src.shape, s))
      f.fail("this source covers no cell centre of " + domain_text(s) +
             " outside the obstacles: it would let nothing in");
    s.sources.push_back(src);
  }
}

void read_sinks(const Reader& r, Scene& s) {
  for (size_t i = 0; i < r.size(); ++i) {
    Shape sh = read_shape(r.at(i), {});
    if (!covers_a_cell(sh, s))
      r.at(i).fail("this sink covers no cell centre of " + domain_text(s) +
                   " outside the obstacles: it would take nothing out");
    s.sinks.push_back(sh);
  }
}

void check_open_faces(const Reader& r, const Scene& s) {
  if (!s.any_open()) return;
  if (s.air >= 0)
    r.fail("open faces take a free surface: a scene with an air phase keeps its box closed");
  // An open face wholly behind obstacles lets nothing out.
  const char* names[] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
  for (int f = 0; f < 6; ++f) {
    if (!s.open[f]) continue;
    int a = f / 2, b = (a + 1) % 3, c = (a + 2) % 3;
    int layer = f % 2 ? s.cells[a] - 1 : 0;
    bool path = false;
    for (int j = 0; j < s.cells[b] && !path; ++j)
      for (int k = 0; k < s.cells[c] && !path; ++k) {
        Vec3 p;
        p[a] = (layer + 0.5) * s.h, p[b] = (j + 0.5) * s.h, p[c] = (k + 0.5) * s.h;
        bool blocked = false;
        for (const Shape& o : s.obstacles) blocked = blocked || o.contains(p);
        for (const Collider& o : s.colliders) blocked = blocked || o.shape.contains(p);
        path = !blocked;
      }
    if (!path)
      r.fail(std::string("the open face ") + names[f] +
             " is covered by obstacles: no liquid can reach it");
  }
}

}  // namespace floe::scene_file
