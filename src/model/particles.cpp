#include "model/particles.hpp"

#include <algorithm>
#include <type_traits>

#include "backend/for_each.hpp"

namespace floe {

void ParticleSet::bind(const Exec& ex) {
  for_each_column(*this, [&](auto& a) { a.bind(ex); });
}

void ParticleSet::resize(Index n) {
  for_each_column(*this, [&](auto& a) { a.resize(n); });
}

namespace {
template <class T>
void gather_column(const Exec& ex, Array<T>& dst, const Array<T>& src, const Array<Index>& which) {
  dst.resize(which.size());
  T* d = dst.data();
  const T* s = src.data();
  const Index* w = which.data();
  FLOE_FOR(ex, which.size(), i, { d[i] = s[w[i]]; });
}

/// column[to] = column[from] for the (to, from) pairs of m. (A named function:
/// nvcc takes no device lambda inside a generic lambda.)
template <class T>
void move_elements(const Exec& ex, Array<T>& column, const Index* m, Index pairs) {
  T* c = column.data();
  FLOE_FOR(ex, pairs, i, { c[m[2 * i]] = c[m[2 * i + 1]]; });
}

ParticleSet gathered(const Exec& ex, ParticleSet& p, const Array<Index>& which) {
  ParticleSet out;
  out.columns = p.columns;
  out.bind(ex);
  zip_columns(out, p, [&](auto& dst, auto& src) { gather_column(ex, dst, src, which); });
  return out;
}
}  // namespace

void select_particles(const Exec& ex, ParticleSet& p, const Array<Index>& keep) {
  // One column at a time: the extra memory is one column's, not a second set.
  for_each_column(p, [&](auto& column) {
    using T = typename std::decay_t<decltype(column)>::value_type;
    Array<T> out(ex, 0);
    gather_column(ex, out, column, keep);
    column.swap(out);
  });
}

void remove_particles(const Exec& ex, ParticleSet& p, const std::vector<Index>& gone) {
  Index n = p.size(), n1 = n - Index(gone.size());
  if (gone.empty()) return;
  // The holes below n1 take the survivors at n1 and above, in order.
  size_t holes = std::lower_bound(gone.begin(), gone.end(), n1) - gone.begin();
  std::vector<Index> pairs;  // to, from
  size_t next_gone = holes;
  for (Index t = n1, h = 0; t < n && h < Index(holes); ++t) {
    if (next_gone < gone.size() && gone[next_gone] == t) {
      ++next_gone;
      continue;
    }
    pairs.push_back(gone[h++]);
    pairs.push_back(t);
  }
  Array<Index> moves(ex, 0);
  moves.from_host(pairs);
  const Index* m = moves.data();
  for_each_column(p, [&](auto& column) { move_elements(ex, column, m, Index(pairs.size() / 2)); });
  p.resize(n1);
}

HostParticles gather_particles(const Exec& ex, ParticleSet& p, const Array<Index>& which) {
  ParticleSet packed = gathered(ex, p, which);
  return to_host(packed);
}

void append_particles(ParticleSet& p, HostParticles& h) {
  Index n0 = p.size(), n = h.size();
  if (n == 0) return;
  p.resize(n0 + n);
  zip_columns(p, h, [&](auto& dst, auto& src) {
    using T = typename std::decay_t<decltype(src)>::value_type;
    memory::copy(dst.data() + n0, dst.on_device(), src.data(), false, sizeof(T) * n);
  });
}

HostParticles to_host(ParticleSet& p) {
  HostParticles h;
  h.columns = p.columns;
  zip_columns(h, p, [](auto& dst, auto& src) { dst = src.to_host(); });
  return h;
}

}  // namespace floe
