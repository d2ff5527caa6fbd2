// Pictures of frames (floe render): particles as shaded discs coloured by
// material, body, temperature or speed, or the surface meshes of floe mesh
// shaded, from a pinhole camera; PNG files, and an MP4 when ffmpeg is present.
#pragma once
#include <mpi.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace floe {

struct Camera {
  double eye[3] = {0, 0, 0}, target[3] = {0, 0, 1}, up[3] = {0, 1, 0};
  double fov = 40;  // vertical field of view, degrees
  int width = 960, height = 540;
};

/// \brief A camera that frames a domain [0, size]: in front (+z), a little
/// above, looking at the centre, the whole box in view.
Camera default_camera(const double size[3], int width = 960, int height = 540);
/// \brief A camera from the same side that frames the box [lo, hi]: its
/// corners fill 90 % of the picture's narrower extent.
Camera framing_camera(const double lo[3], const double hi[3], int width = 960, int height = 540);
struct FrameData;
/// \brief What a picture of the frame must show: its particles (air left
/// out) and obstacles, half a spacing wider, within the domain.
void frame_bounds(const FrameData& d, double lo[3], double hi[3]);

/// \brief Pixel coordinates (x right, y down) and depth of world point p;
/// false when p is behind the camera.
bool project(const Camera& c, const double p[3], double& px, double& py, double& depth);

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major from the top
  std::vector<float> depth;
  Image(int w, int h);
  std::array<std::uint8_t, 3> at(int x, int y) const;
};

/// \brief Discs of world radius `radius` at xyz (3 floats each), nearest in front.
Image render_particles(const Camera& c, const std::vector<float>& xyz,
                       const std::vector<std::array<std::uint8_t, 3>>& color, double radius);

/// \brief Writes an RGB PNG (through a temporary name).
void write_png(const std::string& path, const Image& img);

struct RenderOptions {
  std::string color = "material";  // material | body | temperature | speed
  bool surface = false;            // draw OUT/meshes/*.ply instead of particles
  bool has_camera = false;
  Camera camera;
  int width = 960, height = 540;
  int fps = 30;  // of the movie
};

/// \brief One frame file to a picture (OUT: where its meshes are, for `surface`),
/// obstacles drawn; without a camera, one that frames this frame.
Image render_frame(const std::string& frame, const std::string& out, const RenderOptions& opt);

/// \brief floe render: every frame under OUT/frames to OUT/render/frame_NNNNNN.png
/// (surface_NNNNNN.png with `surface`) (frames shared among the ranks), all from
/// one camera that frames every frame unless one is given, then
/// OUT/render/movie.mp4 at opt.fps if ffmpeg is on PATH (or a line saying it is
/// not). Returns the number of pictures.
int render_frames(const std::string& out, const RenderOptions& opt, MPI_Comm comm);

}  // namespace floe
