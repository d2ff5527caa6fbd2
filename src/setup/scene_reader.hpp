// How the scene file is read (yaml-cpp): a Reader walks the tree with the key
// path it is at, so every error can name file, line and key; each map's keys are
// checked against the ones that place allows. For the scene_*.cpp files alone.
#pragma once
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "model/scene.hpp"

namespace floe::scene_file {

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
Shape read_shape(const Reader& r, const std::vector<std::string>& extra);
/// A mesh obstacle's motion: exactly one of velocity, spin (with pivot),
/// oscillate {amplitude, period} or keyframes [{time, offset, rotation}].
Motion read_motion(const Reader& r, const Shape& shape);
/// The value of an enumerated key: the index of its text among \p names.
int choice(const Reader& r, const std::vector<std::string>& names, const std::string& what);

// The sections of a scene file, each into s (scene_matter.cpp: materials,
// fluids, bodies, air; scene_settings.cpp: time, flip, the solvers, output,
// probes; scene_flow.cpp: sources, sinks, open faces; scene_file.cpp: the
// domain and the file as a whole).
void read_domain(const Reader& r, Scene& s);
void read_materials(const Reader& r, Scene& s);
/// Shapes with a material and a velocity: fluid blocks, or bodies (solid materials).
/// A fluid block of an immiscible liquid is a body too (Sec. 6); it goes to s.bodies.
template <class Block>
void read_blocks(const Reader& r, Scene& s, bool solid, std::vector<Block>& out);
void read_air(const Reader& r, Scene& s);
// scene_flow.cpp: what lets liquid in and out (after the materials and obstacles).
void read_open(const Reader& r, Scene& s);
void read_sources(const Reader& r, Scene& s);
void read_sinks(const Reader& r, Scene& s);
/// An open face needs a free surface (no air phase) and a cell it can drain.
void check_open_faces(const Reader& domain, const Scene& s);
void read_time(const Reader& r, Scene& s);
void read_flip(const Reader& r, Scene& s);
void read_heat(const Reader& r, Scene& s);
void read_pressure(const Reader& r, Scene& s);
void read_output(const Reader& r, Scene& s);
void read_probes(const Reader& r, Scene& s);

}  // namespace floe::scene_file
