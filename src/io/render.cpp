#include "io/render.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "io/output.hpp"

namespace floe {

namespace fs = std::filesystem;

namespace {

void cross(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

void normalise(double v[3]) {
  double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int a = 0; a < 3; ++a) v[a] /= n > 0 ? n : 1;
}

/// The camera's frame: forward f, right r, up u.
void basis(const Camera& c, double f[3], double r[3], double u[3]) {
  for (int a = 0; a < 3; ++a) f[a] = c.target[a] - c.eye[a];
  normalise(f);
  cross(f, c.up, r);
  normalise(r);
  cross(r, f, u);
}

/// Colours of materials and bodies: a palette that tells neighbours apart.
std::array<std::uint8_t, 3> palette(int i) {
  static const std::uint8_t p[8][3] = {{52, 120, 200},  {230, 140, 40},  {90, 170, 80},
                                       {200, 60, 60},   {150, 100, 190}, {140, 90, 60},
                                       {220, 120, 180}, {120, 120, 120}};
  const std::uint8_t* c = p[((i % 8) + 8) % 8];
  return {c[0], c[1], c[2]};
}

/// Blue (low) to red (high) through white.
std::array<std::uint8_t, 3> ramp(double t) {
  t = std::min(1.0, std::max(0.0, t));
  double r = t < 0.5 ? 2 * t : 1.0, b = t < 0.5 ? 1.0 : 2 * (1 - t), g = 1 - std::abs(2 * t - 1);
  return {std::uint8_t(40 + 200 * r), std::uint8_t(40 + 200 * g), std::uint8_t(40 + 200 * b)};
}

std::vector<std::array<std::uint8_t, 3>> colours(const FrameData& d, const std::string& by) {
  size_t n = d.material.size();
  std::vector<std::array<std::uint8_t, 3>> c(n);
  std::vector<double> value(n, 0.0);
  if (by == "temperature" && !d.temperature.empty())
    for (size_t p = 0; p < n; ++p) value[p] = d.temperature[p];
  if (by == "speed")
    for (size_t p = 0; p < n; ++p)
      value[p] = std::sqrt(d.velocity[3 * p] * d.velocity[3 * p] +
                           d.velocity[3 * p + 1] * d.velocity[3 * p + 1] +
                           d.velocity[3 * p + 2] * d.velocity[3 * p + 2]);
  double lo = n ? *std::min_element(value.begin(), value.end()) : 0;
  double hi = n ? *std::max_element(value.begin(), value.end()) : 1;
  for (size_t p = 0; p < n; ++p) {
    if (by == "body")
      c[p] = d.body.empty() || d.body[p] < 0 ? std::array<std::uint8_t, 3>{52, 120, 200}
                                             : palette(d.body[p] + 1);
    else if (by == "temperature" || by == "speed")
      c[p] = ramp(hi > lo ? (value[p] - lo) / (hi - lo) : 0.5);
    else
      c[p] = palette(d.material[p]);
  }
  return c;
}

/// A binary PLY of floe mesh (points, then faces of 3).
void read_ply(const std::string& path, std::vector<float>& pts, std::vector<int>& tri) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  size_t nv = 0, nf = 0;
  while (std::getline(in, line) && line != "end_header") {
    if (line.rfind("element vertex", 0) == 0) nv = std::stoul(line.substr(15));
    if (line.rfind("element face", 0) == 0) nf = std::stoul(line.substr(13));
  }
  pts.resize(3 * nv);
  in.read(reinterpret_cast<char*>(pts.data()), std::streamsize(pts.size() * sizeof(float)));
  tri.resize(3 * nf);
  for (size_t f = 0; f < nf; ++f) {
    unsigned char k;
    in.read(reinterpret_cast<char*>(&k), 1);
    in.read(reinterpret_cast<char*>(&tri[3 * f]), 3 * sizeof(int));
  }
  if (!in) throw std::runtime_error("cannot read the mesh " + path);
}

/// Area-weighted normals at the vertices: shading between them hides the facets.
std::vector<double> vertex_normals(const std::vector<float>& pts, const std::vector<int>& tri) {
  std::vector<double> vn(pts.size(), 0.0);
  for (size_t t = 0; t + 2 < tri.size(); t += 3) {
    double e1[3], e2[3], n[3];
    for (int a = 0; a < 3; ++a) {
      e1[a] = pts[3 * tri[t + 1] + a] - pts[3 * tri[t] + a];
      e2[a] = pts[3 * tri[t + 2] + a] - pts[3 * tri[t] + a];
    }
    cross(e1, e2, n);  // twice the area, outward for floe's winding
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) vn[3 * tri[t + k] + a] += n[a];
  }
  for (size_t v = 0; v < vn.size(); v += 3) normalise(&vn[v]);
  return vn;
}

/// What a surface looks like: its colour and how glossy it is.
struct Look {
  std::array<std::uint8_t, 3> base;
  double specular;  // 0: matte
  bool smooth;      // normals between the vertices (surfaces), or of each face (boxes)
};

/// Triangles shaded per pixel from normals interpolated between the vertices:
/// a key light above and to the left of the camera, a weaker fill from the
/// right, an ambient floor, and a highlight (Blinn-Phong) for glossy looks;
/// depth-tested against what is drawn.
void draw_mesh(const Camera& c, const std::vector<float>& pts, const std::vector<int>& tri,
               const Look& look, Image& img) {
  double f[3], r[3], u[3];
  basis(c, f, r, u);
  double key[3], fill[3], half[3];
  for (int a = 0; a < 3; ++a) {
    key[a] = -f[a] + 0.9 * u[a] - 0.6 * r[a];
    fill[a] = -f[a] + 0.2 * u[a] + 0.8 * r[a];
  }
  normalise(key);
  normalise(fill);
  for (int a = 0; a < 3; ++a) half[a] = key[a] - f[a];
  normalise(half);
  std::vector<double> vn = look.smooth ? vertex_normals(pts, tri) : std::vector<double>{};
  for (size_t t = 0; t + 2 < tri.size(); t += 3) {
    double P[3][3], px[3], py[3], pz[3], fn[3];
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      for (int a = 0; a < 3; ++a) P[k][a] = pts[3 * tri[t + k] + a];
      ok = ok && project(c, P[k], px[k], py[k], pz[k]);
    }
    if (!ok) continue;
    double e1[3], e2[3];
    for (int a = 0; a < 3; ++a) e1[a] = P[1][a] - P[0][a], e2[a] = P[2][a] - P[0][a];
    cross(e1, e2, fn);
    normalise(fn);
    int x0 = std::max(0, int(std::floor(std::min({px[0], px[1], px[2]}))));
    int x1 = std::min(img.width - 1, int(std::ceil(std::max({px[0], px[1], px[2]}))));
    int y0 = std::max(0, int(std::floor(std::min({py[0], py[1], py[2]}))));
    int y1 = std::min(img.height - 1, int(std::ceil(std::max({py[0], py[1], py[2]}))));
    double area = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
    if (area == 0) continue;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        double sx = x + 0.5, sy = y + 0.5;
        double w[3];
        w[0] = ((px[1] - sx) * (py[2] - sy) - (px[2] - sx) * (py[1] - sy)) / area;
        w[1] = ((px[2] - sx) * (py[0] - sy) - (px[0] - sx) * (py[2] - sy)) / area;
        w[2] = 1 - w[0] - w[1];
        if (w[0] < 0 || w[1] < 0 || w[2] < 0) continue;
        float z = float(w[0] * pz[0] + w[1] * pz[1] + w[2] * pz[2]);
        size_t i = size_t(y) * img.width + x;
        if (z >= img.depth[i]) continue;
        img.depth[i] = z;
        double n[3] = {fn[0], fn[1], fn[2]};
        if (look.smooth) {
          n[0] = n[1] = n[2] = 0;
          for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) n[a] += w[k] * vn[3 * tri[t + k] + a];
          normalise(n);
        }
        if (n[0] * f[0] + n[1] * f[1] + n[2] * f[2] > 0)  // the far side seen through a gap
          for (double& a : n) a = -a;
        double dk = std::max(0.0, n[0] * key[0] + n[1] * key[1] + n[2] * key[2]);
        double df = std::max(0.0, n[0] * fill[0] + n[1] * fill[1] + n[2] * fill[2]);
        double sh = std::max(0.0, n[0] * half[0] + n[1] * half[1] + n[2] * half[2]);
        double light = 0.22 + 0.68 * dk + 0.18 * df, spec = look.specular * std::pow(sh, 48);
        for (int k = 0; k < 3; ++k)
          img.rgb[3 * i + k] = std::uint8_t(std::min(255.0, look.base[k] * light + 255 * spec));
      }
  }
}

/// An obstacle box as 12 triangles, wound outward.
void box_mesh(const double* b, std::vector<float>& pts, std::vector<int>& tri) {
  int first = int(pts.size() / 3);
  for (int k = 0; k < 8; ++k)
    for (int a = 0; a < 3; ++a) pts.push_back(float((k >> a) & 1 ? b[3 + a] : b[a]));
  static const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                                  {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& q : faces) {
    for (int k : {q[0], q[1], q[2], q[0], q[2], q[3]}) tri.push_back(first + k);
  }
}

void draw_obstacles(const Camera& c, const FrameData& d, Image& img) {
  std::vector<float> pts;
  std::vector<int> tri;
  for (size_t o = 0; o + 5 < d.obstacles.size(); o += 6) box_mesh(&d.obstacles[o], pts, tri);
  int first = int(pts.size() / 3);  // the mesh obstacles after the boxes
  for (double x : d.obstacle_vertices) pts.push_back(float(x));
  for (int t : d.obstacle_triangles) tri.push_back(first + t);
  if (!tri.empty()) draw_mesh(c, pts, tri, Look{{150, 150, 155}, 0.0, false}, img);
}

}  // namespace

Image::Image(int w, int h)
    : width(w), height(h), rgb(size_t(w) * h * 3), depth(size_t(w) * h, 1e30f) {
  // A soft vertical gradient, light at the top.
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 3; ++k)
        rgb[3 * (size_t(y) * w + x) + k] = std::uint8_t(235 - 50 * y / std::max(1, h - 1));
}

std::array<std::uint8_t, 3> Image::at(int x, int y) const {
  size_t i = 3 * (size_t(y) * width + x);
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

Camera default_camera(const double size[3], int width, int height) {
  const double lo[3] = {0, 0, 0};
  return framing_camera(lo, size, width, height);
}

Camera framing_camera(const double lo[3], const double hi[3], int width, int height) {
  Camera c;
  c.width = width, c.height = height;
  for (int a = 0; a < 3; ++a) c.target[a] = 0.5 * (lo[a] + hi[a]);
  double dir[3] = {0.35, 0.45, 1.0};  // in front (+z), a little above and to the right
  normalise(dir);
  double diag = 0;
  for (int a = 0; a < 3; ++a) diag += (hi[a] - lo[a]) * (hi[a] - lo[a]);
  // From the distance that fits the bounding sphere, closer or farther until
  // the box's corners fill 90 % of the picture's narrower side.
  double dist = std::max(1e-6, 0.5 * std::sqrt(diag) / std::sin(0.5 * c.fov * M_PI / 180.0));
  for (int it = 0; it < 6; ++it) {
    for (int a = 0; a < 3; ++a) c.eye[a] = c.target[a] + dist * dir[a];
    double fill = 0;
    for (int k = 0; k < 8; ++k) {
      double p[3], px, py, z;
      for (int a = 0; a < 3; ++a) p[a] = (k >> a) & 1 ? hi[a] : lo[a];
      if (!project(c, p, px, py, z)) {
        fill = 2;
        break;
      }
      fill = std::max({fill, std::abs(px - 0.5 * width) / (0.5 * width),
                       std::abs(py - 0.5 * height) / (0.5 * height)});
    }
    if (fill <= 0) break;
    dist *= fill / 0.9;
  }
  for (int a = 0; a < 3; ++a) c.eye[a] = c.target[a] + dist * dir[a];
  return c;
}

void frame_bounds(const FrameData& d, double lo[3], double hi[3]) {
  for (int a = 0; a < 3; ++a) lo[a] = 1e300, hi[a] = -1e300;
  for (size_t p = 0; p < d.material.size(); ++p) {
    if (!d.material_kind.empty() && d.material_kind[d.material[p]] == kKindAir) continue;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], double(d.position[3 * p + a]));
      hi[a] = std::max(hi[a], double(d.position[3 * p + a]));
    }
  }
  for (size_t o = 0; o + 5 < d.obstacles.size(); o += 6)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], d.obstacles[o + a]);
      hi[a] = std::max(hi[a], d.obstacles[o + 3 + a]);
    }
  for (size_t v = 0; v + 2 < d.obstacle_vertices.size(); v += 3)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], d.obstacle_vertices[v + a]);
      hi[a] = std::max(hi[a], d.obstacle_vertices[v + a]);
    }
  // Half a spacing past the outer particles (where their volume ends); an
  // empty frame shows the domain.
  for (int a = 0; a < 3; ++a) {
    if (lo[a] > hi[a]) lo[a] = 0, hi[a] = d.domain[a];
    lo[a] = std::max(0.0, lo[a] - 0.5 * d.spacing);
    hi[a] = std::min(d.domain[a] > 0 ? d.domain[a] : hi[a] + 1, hi[a] + 0.5 * d.spacing);
  }
}

bool project(const Camera& c, const double p[3], double& px, double& py, double& depth) {
  double f[3], r[3], u[3], d[3];
  basis(c, f, r, u);
  for (int a = 0; a < 3; ++a) d[a] = p[a] - c.eye[a];
  depth = d[0] * f[0] + d[1] * f[1] + d[2] * f[2];
  if (depth <= 1e-9) return false;
  double scale = 0.5 * c.height / std::tan(0.5 * c.fov * M_PI / 180.0);
  px = 0.5 * c.width + scale * (d[0] * r[0] + d[1] * r[1] + d[2] * r[2]) / depth;
  py = 0.5 * c.height - scale * (d[0] * u[0] + d[1] * u[1] + d[2] * u[2]) / depth;
  return true;
}

Image render_particles(const Camera& c, const std::vector<float>& xyz,
                       const std::vector<std::array<std::uint8_t, 3>>& color, double radius) {
  Image img(c.width, c.height);
  double scale = 0.5 * c.height / std::tan(0.5 * c.fov * M_PI / 180.0);
  for (size_t p = 0; 3 * p + 2 < xyz.size(); ++p) {
    double q[3] = {xyz[3 * p], xyz[3 * p + 1], xyz[3 * p + 2]}, px, py, z;
    if (!project(c, q, px, py, z)) continue;
    double rad = std::max(0.75, radius * scale / z);
    int x0 = std::max(0, int(px - rad)), x1 = std::min(c.width - 1, int(px + rad));
    int y0 = std::max(0, int(py - rad)), y1 = std::min(c.height - 1, int(py + rad));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        double dx = (x + 0.5 - px) / rad, dy = (y + 0.5 - py) / rad, r2 = dx * dx + dy * dy;
        if (r2 > 1) continue;
        size_t i = size_t(y) * c.width + x;
        if (z >= img.depth[i]) continue;
        img.depth[i] = float(z);
        double shade = 0.55 + 0.45 * std::sqrt(1 - r2);  // a sphere's look
        for (int k = 0; k < 3; ++k) img.rgb[3 * i + k] = std::uint8_t(color[p][k] * shade);
      }
  }
  return img;
}

void write_png(const std::string& path, const Image& img) {
  std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + tmp);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    throw std::runtime_error("libpng failed on " + tmp);
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, img.width, img.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < img.height; ++y)
    png_write_row(png, const_cast<png_bytep>(&img.rgb[3 * size_t(y) * img.width]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
  fs::rename(tmp, path);
}

Image render_frame(const std::string& frame, const std::string& out, const RenderOptions& opt) {
  FrameData d = read_frame(frame);
  Camera cam = opt.camera;
  if (!opt.has_camera) {
    double lo[3], hi[3];
    frame_bounds(d, lo, hi);
    cam = framing_camera(lo, hi, opt.width, opt.height);
  }
  std::string stem = fs::path(frame).stem().string(), number = stem.substr(stem.find('_') + 1);
  Image img(cam.width, cam.height);
  draw_obstacles(cam, d, img);
  if (opt.surface) {
    for (const char* phase : {"fluid", "solid"}) {
      fs::path ply = fs::path(out) / "meshes" / (std::string(phase) + "_" + number + ".ply");
      if (!fs::exists(ply)) continue;
      std::vector<float> pts;
      std::vector<int> tri;
      read_ply(ply.string(), pts, tri);
      bool fluid = std::string(phase) == "fluid";
      draw_mesh(cam, pts, tri, fluid ? Look{palette(0), 0.45, true} : Look{palette(1), 0.1, true},
                img);
    }
    return img;
  }
  // Air is not drawn: it fills the box.
  std::vector<float> xyz;
  std::vector<std::array<std::uint8_t, 3>> c = colours(d, opt.color), shown;
  for (size_t p = 0; p < d.material.size(); ++p) {
    if (!d.material_kind.empty() && d.material_kind[d.material[p]] == kKindAir) continue;
    xyz.insert(xyz.end(), &d.position[3 * p], &d.position[3 * p] + 3);
    shown.push_back(c[p]);
  }
  Image parts = render_particles(cam, xyz, shown, 0.5 * d.spacing);
  for (size_t i = 0; i < parts.depth.size(); ++i)  // the obstacles in front of particles stay
    if (parts.depth[i] < img.depth[i]) {
      img.depth[i] = parts.depth[i];
      for (int k = 0; k < 3; ++k) img.rgb[3 * i + k] = parts.rgb[3 * i + k];
    }
  return img;
}

int render_frames(const std::string& out, const RenderOptions& opt, MPI_Comm comm) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  fs::path dir = fs::path(out) / "frames", pics = fs::path(out) / "render";
  if (!fs::is_directory(dir)) throw std::runtime_error("no frames in " + dir.string());
  std::vector<std::string> frames;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".h5") frames.push_back(e.path().string());
  std::sort(frames.begin(), frames.end());
  if (rank == 0) fs::create_directories(pics);
  MPI_Barrier(comm);
  const std::string prefix = opt.surface ? "surface_" : "frame_";
  // One camera for the whole movie: it frames what every frame holds.
  RenderOptions one = opt;
  if (!opt.has_camera) {
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, flo[3], fhi[3];
    for (size_t i = rank; i < frames.size(); i += size) {
      frame_bounds(read_frame(frames[i]), flo, fhi);
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], flo[a]), hi[a] = std::max(hi[a], fhi[a]);
    }
    MPI_Allreduce(MPI_IN_PLACE, lo, 3, MPI_DOUBLE, MPI_MIN, comm);
    MPI_Allreduce(MPI_IN_PLACE, hi, 3, MPI_DOUBLE, MPI_MAX, comm);
    one.camera = framing_camera(lo, hi, opt.width, opt.height);
    one.has_camera = true;
  }
  int drawn = 0;
  for (size_t i = rank; i < frames.size(); i += size) {
    std::string stem = fs::path(frames[i]).stem().string(),
                number = stem.substr(stem.find('_') + 1);
    Image img = render_frame(frames[i], out, one);
    write_png((pics / (prefix + number + ".png")).string(), img);
    ++drawn;
  }
  int total = 0;
  MPI_Allreduce(&drawn, &total, 1, MPI_INT, MPI_SUM, comm);
  bool ffmpeg = std::system("command -v ffmpeg > /dev/null 2>&1") == 0;
  if (rank == 0 && total > 1 && !ffmpeg)
    std::printf("floe render: no movie (ffmpeg is not on PATH; Debian: apt install ffmpeg)\n");
  if (rank == 0 && total > 1 && ffmpeg) {
    std::string cmd = "ffmpeg -y -loglevel error -framerate " + std::to_string(opt.fps) +
                      " -pattern_type glob -i '" + (pics / (prefix + "*.png")).string() +
                      "' -pix_fmt yuv420p -vf " + "'pad=ceil(iw/2)*2:ceil(ih/2)*2' '" +
                      (pics / (opt.surface ? "surface.mp4" : "movie.mp4")).string() + "'";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "floe render: ffmpeg failed\n");
  }
  return total;
}

}  // namespace floe
