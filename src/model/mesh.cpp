#include "model/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace floe {

namespace {

void bound(TriangleMesh& m) {
  m.lo = {1e300, 1e300, 1e300};
  m.hi = {-1e300, -1e300, -1e300};
  for (auto& v : m.vertices)
    for (int a = 0; a < 3; ++a)
      m.lo[a] = std::min(m.lo[a], v[a]), m.hi[a] = std::max(m.hi[a], v[a]);
}

TriangleMesh read_obj(std::istream& in, const std::string& path) {
  TriangleMesh m;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      std::array<double, 3> v;
      if (!(s >> v[0] >> v[1] >> v[2]))
        throw std::runtime_error(path + ":" + std::to_string(n) + ": a vertex needs 3 numbers");
      m.vertices.push_back(v);
    } else if (tag == "f") {
      std::vector<int> idx;
      for (std::string w; s >> w;) {
        int i = std::stoi(w.substr(0, w.find('/')));
        idx.push_back(i < 0 ? int(m.vertices.size()) + i : i - 1);
      }
      if (idx.size() < 3)
        throw std::runtime_error(path + ":" + std::to_string(n) + ": a face needs 3 vertices");
      for (size_t k = 1; k + 1 < idx.size(); ++k)
        m.triangles.push_back({idx[0], idx[k], idx[k + 1]});
    }
  }
  for (auto& t : m.triangles)
    for (int i : t)
      if (i < 0 || i >= int(m.vertices.size()))
        throw std::runtime_error(path + ": a face refers to vertex " + std::to_string(i + 1) +
                                 " of " + std::to_string(m.vertices.size()));
  return m;
}

TriangleMesh read_stl(const std::string& bytes, const std::string& path) {
  TriangleMesh m;
  auto add = [&](const float* p) {
    int base = int(m.vertices.size());
    for (int k = 0; k < 3; ++k) m.vertices.push_back({p[3 * k], p[3 * k + 1], p[3 * k + 2]});
    m.triangles.push_back({base, base + 1, base + 2});
  };
  if (bytes.size() >= 84) {
    std::uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50ull * n) {  // binary
      for (std::uint32_t t = 0; t < n; ++t) {
        float p[9];
        std::memcpy(p, bytes.data() + 84 + 50ull * t + 12, sizeof p);
        add(p);
      }
      return m;
    }
  }
  std::istringstream s(bytes);
  std::string w;
  float p[9];
  int k = 0;
  while (s >> w)
    if (w == "vertex") {
      if (!(s >> p[3 * k] >> p[3 * k + 1] >> p[3 * k + 2]))
        throw std::runtime_error(path + ": a vertex needs 3 numbers");
      if (++k == 3) add(p), k = 0;
    }
  return m;
}

}  // namespace

TriangleMesh read_mesh(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the mesh");
  std::string ext = path.size() > 4 ? path.substr(path.size() - 4) : "";
  for (char& c : ext) c = char(std::tolower(c));
  TriangleMesh m;
  if (ext == ".obj") {
    m = read_obj(in, path);
  } else if (ext == ".stl") {
    std::stringstream ss;
    ss << in.rdbuf();
    m = read_stl(ss.str(), path);
  } else {
    throw std::runtime_error(path + ": a mesh is .obj or .stl");
  }
  if (m.triangles.empty()) throw std::runtime_error(path + ": the mesh has no triangles");
  bound(m);
  return m;
}

void TriangleMesh::place(const std::array<double, 3>& center, double size) {
  double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  double s = extent > 0 ? size / extent : 1.0;
  std::array<double, 3> mid;
  for (int a = 0; a < 3; ++a) mid[a] = 0.5 * (lo[a] + hi[a]);
  for (auto& v : vertices)
    for (int a = 0; a < 3; ++a) v[a] = center[a] + s * (v[a] - mid[a]);
  bound(*this);
}

bool TriangleMesh::contains(const std::array<double, 3>& p) const {
  for (int a = 0; a < 3; ++a)
    if (p[a] < lo[a] || p[a] > hi[a]) return false;
  // Sum of the signed solid angles of the triangles seen from p (Van Oosterom
  // and Strackee); 4 pi inside a closed, outward-oriented mesh, 0 outside.
  double total = 0;
  for (const auto& t : triangles) {
    double a[3], b[3], c[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = vertices[t[0]][k] - p[k];
      b[k] = vertices[t[1]][k] - p[k];
      c[k] = vertices[t[2]][k] - p[k];
    }
    double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    double lb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    double lc = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0]);
    double ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    double bc = b[0] * c[0] + b[1] * c[1] + b[2] * c[2];
    double ca = c[0] * a[0] + c[1] * a[1] + c[2] * a[2];
    total += 2 * std::atan2(det, la * lb * lc + ab * lc + bc * la + ca * lb);
  }
  return std::abs(total) > 2 * M_PI;  // winding number above 1/2 (either orientation)
}

TriangleMesh box_mesh(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  TriangleMesh m;
  for (int v = 0; v < 8; ++v)  // corner v: bit a set is hi on axis a
    m.vertices.push_back({v & 1 ? hi[0] : lo[0], v & 2 ? hi[1] : lo[1], v & 4 ? hi[2] : lo[2]});
  // Each face as a quad wound counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  m.lo = lo, m.hi = hi;
  return m;
}

long long open_edges(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : m.triangles)
    for (int e = 0; e < 3; ++e) {
      int a = t[e], b = t[(e + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  long long open = 0;
  for (const auto& [edge, n] : uses) open += n != 2;
  return open;
}

}  // namespace floe
