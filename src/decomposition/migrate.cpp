#include "decomposition/migrate.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <vector>

#include "backend/scan.hpp"

namespace floe {

namespace {

constexpr int kStay = 13;  // (0,0,0) in the code (dx+1) + 3 (dy+1) + 9 (dz+1)

std::vector<char> serialise(HostParticles& h) {
  std::vector<char> out;
  for_each_column(h, [&](auto& col) {
    size_t bytes = sizeof(typename std::decay_t<decltype(col)>::value_type) * col.size();
    size_t at = out.size();
    out.resize(at + bytes);
    if (bytes) std::memcpy(out.data() + at, col.data(), bytes);
  });
  return out;
}

HostParticles deserialise(const std::vector<char>& in, Index n, ParticleColumns columns) {
  HostParticles h;
  h.columns = columns;
  size_t at = 0;
  for_each_column(h, [&](auto& col) {
    col.resize(n);
    size_t bytes = sizeof(typename std::decay_t<decltype(col)>::value_type) * n;
    if (bytes) std::memcpy(col.data(), in.data() + at, bytes);
    at += bytes;
  });
  return h;
}

/// Which neighbour owns a particle at x now: kStay when this rank does, or when
/// no rank lies that way (which the domain clamp in advect makes impossible).
struct Destination {
  double h;
  int lo[3], hi[3];
  int has_lo[3], has_hi[3];  // a neighbour below / above on the axis
  FLOE_HD int operator()(const Vec3f& x) const {
    double q[3] = {x.x / h, x.y / h, x.z / h};
    int d[3];
    for (int a = 0; a < 3; ++a)
      d[a] = (q[a] < lo[a] && has_lo[a]) ? -1 : ((q[a] >= hi[a] && has_hi[a]) ? 1 : 0);
    return (d[0] + 1) + 3 * (d[1] + 1) + 9 * (d[2] + 1);
  }
};

Destination destination(const Decomposition& dec, const GridView& v) {
  Destination d{v.h, {v.lo[0], v.lo[1], v.lo[2]}, {v.hi[0], v.hi[1], v.hi[2]}, {}, {}};
  for (int a = 0; a < 3; ++a) {
    d.has_lo[a] = dec.coords[a] > 0;
    d.has_hi[a] = dec.coords[a] < dec.dims[a] - 1;
  }
  return d;
}

}  // namespace

std::vector<HostParticles> exchange_particles(const Exec& ex, const Decomposition& dec,
                                              ParticleSet& p,
                                              const std::vector<std::vector<Index>>& out) {
  // Counts first, then the packed particles, with every existing neighbour.
  std::vector<int> peer(27, MPI_PROC_NULL);
  std::vector<long long> nsend(27, 0), nrecv(27, 0);
  for (int k = 0; k < 27; ++k) {
    if (k == kStay) continue;
    peer[k] = dec.neighbour(k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1);
    nsend[k] = Index(out[k].size());
  }
  std::vector<MPI_Request> req;
  for (int k = 0; k < 27; ++k) {
    if (peer[k] == MPI_PROC_NULL) continue;
    req.emplace_back();
    MPI_Irecv(&nrecv[k], 1, MPI_LONG_LONG, peer[k], 200 + (26 - k), dec.comm, &req.back());
    req.emplace_back();
    MPI_Isend(&nsend[k], 1, MPI_LONG_LONG, peer[k], 200 + k, dec.comm, &req.back());
  }
  MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);

  std::vector<std::vector<char>> sbuf(27), rbuf(27);
  size_t per_particle = 0;
  HostParticles none;
  none.columns = p.columns;
  for_each_column(none, [&](auto& col) {
    per_particle += sizeof(typename std::decay_t<decltype(col)>::value_type);
  });
  req.clear();
  for (int k = 0; k < 27; ++k) {
    if (peer[k] == MPI_PROC_NULL) continue;
    if (nsend[k] > 0) {
      Array<Index> which(ex, 0);
      which.from_host(out[k]);
      HostParticles hp = gather_particles(ex, p, which);
      sbuf[k] = serialise(hp);
      req.emplace_back();
      MPI_Isend(sbuf[k].data(), int(sbuf[k].size()), MPI_BYTE, peer[k], 300 + k, dec.comm,
                &req.back());
    }
    if (nrecv[k] > 0) {
      rbuf[k].resize(per_particle * nrecv[k]);
      req.emplace_back();
      MPI_Irecv(rbuf[k].data(), int(rbuf[k].size()), MPI_BYTE, peer[k], 300 + (26 - k), dec.comm,
                &req.back());
    }
  }
  MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);
  std::vector<HostParticles> in;
  for (int k = 0; k < 27; ++k)
    if (nrecv[k] > 0) in.push_back(deserialise(rbuf[k], nrecv[k], p.columns));
  return in;
}

ParticleSet ghost_copies(const Exec& ex, const Decomposition& dec, const GridView& v,
                         ParticleSet& p, double margin, bool bodies_only) {
  ParticleSet ghosts;
  ghosts.columns = p.columns;
  ghosts.bind(ex);
  if (dec.size == 1) return ghosts;
  // A particle within `margin` of a face, edge or corner of the box goes to the
  // neighbour on that side: one bit per direction.
  Array<int> mask(ex, p.size());
  int* m = mask.data();
  const Vec3f* x = p.x.data();
  const int* body = p.body.data();
  double h = v.h;
  double lo[3] = {v.lo[0] * h + margin, v.lo[1] * h + margin, v.lo[2] * h + margin};
  double hi[3] = {v.hi[0] * h - margin, v.hi[1] * h - margin, v.hi[2] * h - margin};
  double l0 = lo[0], l1 = lo[1], l2 = lo[2], u0 = hi[0], u1 = hi[1], u2 = hi[2];
  parallel_for(
      ex, p.size(), FLOE_LAMBDA(Index i) {
        m[i] = 0;
        if (bodies_only && body[i] < 0) return;
        double q[3] = {x[i].x, x[i].y, x[i].z}, L[3] = {l0, l1, l2}, U[3] = {u0, u1, u2};
        int side[3][3];  // side[a][d + 1]: near the low (d = -1) / high (d = 1) face, or always (d
                         // = 0)
        for (int a = 0; a < 3; ++a)
          side[a][0] = q[a] < L[a], side[a][1] = 1, side[a][2] = q[a] >= U[a];
        for (int k = 0; k < 27; ++k)
          if (k != kStay && side[0][k % 3] && side[1][(k / 3) % 3] && side[2][k / 9])
            m[i] |= 1 << k;
      });
  std::vector<int> hm = mask.to_host();
  std::vector<std::vector<Index>> out(27);
  for (Index i = 0; i < Index(hm.size()); ++i)
    for (int k = 0; k < 27; ++k)
      if (hm[i] >> k & 1) out[k].push_back(i);
  for (HostParticles& hp : exchange_particles(ex, dec, p, out)) append_particles(ghosts, hp);
  return ghosts;
}

Index migrate_particles(const Exec& ex, const Decomposition& dec, const GridView& v,
                        ParticleSet& p) {
  if (dec.size == 1) return 0;
  // Only the leavers come to the host (few per step), with where they go: the
  // destination is found in the compaction's test and again for the leavers.
  Destination to_rank = destination(dec, v);
  const Vec3f* x = p.x.data();
  Array<int> leaving = indices_where(
      ex, p.size(), FLOE_LAMBDA(Index i) { return to_rank(x[i]) != kStay; });
  Array<int> where(ex, leaving.size());
  const int* li = leaving.data();
  int* w = where.data();
  parallel_for(
      ex, leaving.size(), FLOE_LAMBDA(Index j) { w[j] = to_rank(x[li[j]]); });
  std::vector<int> who = leaving.to_host(), to = where.to_host();
  double local = double(who.size()), total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, dec.comm);
  if (total == 0) return 0;

  std::vector<std::vector<Index>> out(27);
  for (size_t j = 0; j < who.size(); ++j) out[to[j]].push_back(who[j]);
  std::vector<HostParticles> in = exchange_particles(ex, dec, p, out);
  remove_particles(ex, p, std::vector<Index>(who.begin(), who.end()));
  for (HostParticles& hp : in) append_particles(p, hp);
  return Index(total);
}

void redistribute_particles(const Exec& ex, const Decomposition& dec, double h, ParticleSet& p) {
  HostParticles hp = to_host(p);
  std::vector<std::vector<Index>> to(dec.size);
  for (Index i = 0; i < hp.size(); ++i) {
    double q[3] = {hp.x[i].x / h, hp.x[i].y / h, hp.x[i].z / h};
    Int3 c;
    for (int a = 0; a < 3; ++a) {
      int cell = std::min(std::max(int(std::floor(q[a])), 0), dec.cells[a] - 1);
      c[a] = dec.owner_coord(a, cell);
    }
    to[dec.rank_at(c)].push_back(i);
  }
  // Counted in particles (one MPI type of a particle's bytes), so a rank may
  // send more than 2 GiB.
  size_t per_particle = 0;
  HostParticles none;
  none.columns = hp.columns;
  for_each_column(none, [&](auto& col) {
    per_particle += sizeof(typename std::decay_t<decltype(col)>::value_type);
  });
  MPI_Datatype particle;
  MPI_Type_contiguous(int(per_particle), MPI_BYTE, &particle);
  MPI_Type_commit(&particle);
  std::vector<char> send;
  std::vector<int> sn(dec.size), sdispl(dec.size), rn(dec.size), rdispl(dec.size);
  for (int r = 0; r < dec.size; ++r) {
    HostParticles part;
    part.columns = hp.columns;
    zip_columns(part, hp, [&](auto& col, const auto& src) {
      for (Index i : to[r]) col.push_back(src[i]);
    });
    std::vector<char> bytes = serialise(part);
    sdispl[r] = int(send.size() / per_particle), sn[r] = int(to[r].size());
    send.insert(send.end(), bytes.begin(), bytes.end());
  }
  MPI_Alltoall(sn.data(), 1, MPI_INT, rn.data(), 1, MPI_INT, dec.comm);
  long long total = 0;
  for (int r = 0; r < dec.size; ++r) rdispl[r] = int(total), total += rn[r];
  std::vector<char> recv(size_t(total) * per_particle);
  MPI_Alltoallv(send.data(), sn.data(), sdispl.data(), particle, recv.data(), rn.data(),
                rdispl.data(), particle, dec.comm);
  MPI_Type_free(&particle);
  p.resize(0);
  for (int r = 0; r < dec.size; ++r) {
    if (rn[r] == 0) continue;
    auto from = recv.begin() + std::ptrdiff_t(rdispl[r]) * std::ptrdiff_t(per_particle);
    std::vector<char> chunk(from, from + std::ptrdiff_t(rn[r]) * std::ptrdiff_t(per_particle));
    HostParticles in = deserialise(chunk, rn[r], p.columns);
    append_particles(p, in);
  }
}

namespace {

/// Calls f(index in v) for each cell of the overlap of [alo, ahi) and [blo, bhi),
/// x fastest: the order both ends of a message agree on.
template <class F>
void for_overlap(const GridView& v, const Int3& alo, const Int3& ahi, const Int3& blo,
                 const Int3& bhi, F f) {
  Int3 lo, hi;
  for (int a = 0; a < 3; ++a) lo[a] = std::max(alo[a], blo[a]), hi[a] = std::min(ahi[a], bhi[a]);
  for (int k = lo[2]; k < hi[2]; ++k)
    for (int j = lo[1]; j < hi[1]; ++j)
      for (int i = lo[0]; i < hi[0]; ++i) f(v.idx(i, j, k));
}

}  // namespace

void redistribute_cells(const Decomposition& from, const GridView& vin, const Array<double>& in,
                        const Decomposition& to, const GridView& vout, Array<double>& out) {
  std::vector<double> src = in.to_host(), dst = out.to_host(), send, recv;
  int n = from.size;
  std::vector<int> sn(n), sdispl(n), rn(n), rdispl(n);
  Int3 lo, hi;
  for (int r = 0; r < n; ++r) {
    to.box_of(r, lo, hi);
    sdispl[r] = int(send.size());
    for_overlap(vin, from.lo, from.hi, lo, hi, [&](Index l) { send.push_back(src[l]); });
    sn[r] = int(send.size()) - sdispl[r];
  }
  int total = 0;
  for (int r = 0; r < n; ++r) {
    from.box_of(r, lo, hi);
    rdispl[r] = total;
    for_overlap(vout, to.lo, to.hi, lo, hi, [&](Index) { ++total; });
    rn[r] = total - rdispl[r];
  }
  recv.resize(total);
  MPI_Alltoallv(send.data(), sn.data(), sdispl.data(), MPI_DOUBLE, recv.data(), rn.data(),
                rdispl.data(), MPI_DOUBLE, from.comm);
  for (int r = 0, at = 0; r < n; ++r) {
    from.box_of(r, lo, hi);
    for_overlap(vout, to.lo, to.hi, lo, hi, [&](Index l) { dst[l] = recv[at++]; });
  }
  out.from_host(dst);
}

}  // namespace floe
