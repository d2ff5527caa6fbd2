#include "io/probes.hpp"

#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "backend/for_each.hpp"
#include "kernels/sample_k.hpp"

namespace floe {

namespace {

SampleFields sample_fields(const Simulation& sim) {
  const MacGrid& g = sim.grid;
  bool heat = g.temperature.size() == g.view.count();
  return SampleFields{g.pressure.data(),
                      {g.u[0].data(), g.u[1].data(), g.u[2].data()},
                      g.fraction.data(),
                      heat ? g.temperature.data() : nullptr,
                      pressure_to_pascals(sim)};
}

const char* const kQuantity[kSampleValues] = {"pressure", "u", "v", "w", "fraction", "temperature"};

int quantities(const Scene& scene) {
  return scene.heat.on ? kSampleValues : kSampleValues - 1;
}

}  // namespace

std::vector<ProbePoint> probe_points(const Scene& scene) {
  std::vector<ProbePoint> pts;
  for (const ProbeSpec& p : scene.probes)
    for (int c = 0; c < p.count; ++c) {
      double s = p.count > 1 ? double(c) / (p.count - 1) : 0.0;
      ProbePoint q{p.count > 1 ? p.name + "_" + std::to_string(c) : p.name, {}};
      for (int a = 0; a < 3; ++a) q.x[a] = p.from[a] + s * (p.to[a] - p.from[a]);
      pts.push_back(q);
    }
  return pts;
}

Probes::Probes(const Simulation& sim)
    : quantities_(quantities(sim.scene)), at_(sim.exec, 0), out_(sim.exec, 0) {
  std::vector<double> xs;
  for (const ProbePoint& p : probe_points(sim.scene)) {
    names_.push_back(p.name);
    xs.insert(xs.end(), p.x.begin(), p.x.end());
  }
  points_ = int(names_.size());
  at_.from_host(xs);
  out_.resize(Index(points_) * kSampleValues);
}

std::string Probes::header() const {
  std::string h = "step,time";
  for (const std::string& name : names_)
    for (int q = 0; q < quantities_; ++q) h += "," + name + "_" + kQuantity[q];
  return h;
}

std::string Probes::row(Simulation& sim) {
  const GridView v = sim.grid.view;
  const SampleFields f = sample_fields(sim);
  const double* X = at_.data();
  double* O = out_.data();
  // A point's owner reads it; every other rank gives zeros, so the sum is the value.
  FLOE_FOR(sim.exec, points_, p, {
    double frac[3];
    int c[3];
    for (int a = 0; a < 3; ++a) c[a] = cell_of(v, a, X[3 * p + a], frac[a]);
    double* o = O + p * kSampleValues;
    for (int q = 0; q < kSampleValues; ++q) o[q] = 0.0;
    if (v.owned(c[0], c[1], c[2])) sample_cell(v, f, c[0], c[1], c[2], frac, o);
  });
  std::vector<double> local = out_.to_host(), sum(local.size());
  MPI_Reduce(local.data(), sum.data(), int(local.size()), MPI_DOUBLE, MPI_SUM, 0, sim.dec.comm);
  if (sim.dec.rank != 0) return "";
  std::ostringstream r;
  r << std::setprecision(9) << sim.step << ',' << sim.time;
  for (int p = 0; p < points_; ++p)
    for (int q = 0; q < quantities_; ++q) r << ',' << sum[size_t(p) * kSampleValues + q];
  return r.str();
}

CellField cell_field(Simulation& sim, const std::string& name) {
  const Exec& ex = sim.exec;
  const GridView v = sim.grid.view;
  const SampleFields f = sample_fields(sim);
  int q = name == "pressure"      ? 0
          : name == "velocity"    ? 1
          : name == "fraction"    ? 4
          : name == "temperature" ? 5
                                  : -1;
  if (q < 0) throw std::invalid_argument("cell_field: no field '" + name + "'");
  CellField c{name, name == "velocity" ? 3 : 1, {}};
  const int nc = c.components;
  const int nx = v.hi[0] - v.lo[0], ny = v.hi[1] - v.lo[1];
  Array<float> out(ex, v.owned_count() * nc);
  float* O = out.data();
  FLOE_FOR(ex, v.owned_count(), o, {
    int i = v.lo[0] + int(o % nx), j = v.lo[1] + int(o / nx % ny), k = v.lo[2] + int(o / nx / ny);
    const double centre[3] = {0.5, 0.5, 0.5};
    double s[kSampleValues];
    sample_cell(v, f, i, j, k, centre, s);
    for (int m = 0; m < nc; ++m) O[o * nc + m] = float(s[q + m]);
  });
  c.values = out.to_host();
  return c;
}

}  // namespace floe
