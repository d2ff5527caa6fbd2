// Probes and grid fields: the grid's pressure, velocity, liquid fraction and
// temperature read where a user asks, for analysis beside the particles.
// Probes (scene key probes) are sampled every step into OUT/probes.csv; grid
// fields (output.fields) go into each frame's HDF5 file (output.cpp).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "state/simulation.hpp"

namespace floe {

/// \brief One sampled point: its CSV column prefix and position [m].
struct ProbePoint {
  std::string name;
  std::array<double, 3> x;
};

/// \brief The scene's probes as points: a line of count points gives name_0 .. name_{count-1}.
std::vector<ProbePoint> probe_points(const Scene& scene);

/// \brief The scene's probes, their positions on the backend once for the run.
class Probes {
 public:
  explicit Probes(const Simulation& sim);
  bool empty() const { return points_ == 0; }
  /// The columns of probes.csv: step, time, then per point name_pressure [Pa],
  /// name_u, name_v, name_w [m/s], name_fraction, and name_temperature when the
  /// scene has heat.
  std::string header() const;
  /// The current step's row of probes.csv (on rank 0; other ranks get an empty
  /// string). Each point is read by the rank that owns its cell; one reduction
  /// gathers them (collective).
  std::string row(Simulation& sim);

 private:
  std::vector<std::string> names_;
  int points_ = 0, quantities_ = 0;
  Array<double> at_, out_;  // positions (3 a point) and what they read
};

/// \brief A cell-centred grid field of this rank's owned box, x fastest then y
/// then z, `components` values per cell: pressure [Pa], velocity (3, the mean
/// of each axis's two faces), fraction, temperature (this rank alone, no MPI).
struct CellField {
  std::string name;
  int components = 1;
  std::vector<float> values;
};
CellField cell_field(Simulation& sim, const std::string& name);

}  // namespace floe
