#include "decomposition/halo.hpp"

#include <cstring>

#include "floe/comm_clock.hpp"

namespace floe {

namespace {
/// Local index range along one axis.
struct Span {
  int lo, hi;
};
}  // namespace

template <class T>
void pack_box(const Exec& ex, const GridView& v, const T* field, const LocalBox& b, T* buf) {
  LocalBox bb = b;
  parallel_for(
      ex, b.count(), FLOE_LAMBDA(Index l) { buf[l] = field[bb.field_index(v, l)]; });
}

template <class T>
void unpack_box(const Exec& ex, const GridView& v, T* field, const LocalBox& b, const T* buf,
                bool add) {
  LocalBox bb = b;
  parallel_for(
      ex, b.count(), FLOE_LAMBDA(Index l) {
        Index f = bb.field_index(v, l);
        field[f] = add ? field[f] + buf[l] : buf[l];
      });
}

Halo::Halo(const Exec& ex, const Decomposition& dec, const GridView& view)
    : ex_(ex), comm_(dec.comm), view_(view) {
  for (int s = 0; s < 2; ++s) {
    dev_send_[s].bind(ex);
    dev_recv_[s].bind(ex);
  }
  build(dec);
}

void Halo::build(const Decomposition& dec) {
  const int G = kGhost;
  for (int a = 0; a < 3; ++a) {
    int n = view_.hi[a] - view_.lo[a];
    // Along the exchange axis. Low ghost: [0, G); high ghost: [G+n, G+n+G+1).
    Span low_ghost{0, G}, high_ghost{G + n, view_.ex[a]};
    Span low_owned{G, 2 * G + 1}, high_owned{n, G + n};  // what the neighbours' ghosts mirror
    Exchange gx, sx;
    gx.axis = sx.axis = a;
    gx.peer[0] = sx.peer[0] = dec.neighbour(a == 0 ? -1 : 0, a == 1 ? -1 : 0, a == 2 ? -1 : 0);
    gx.peer[1] = sx.peer[1] = dec.neighbour(a == 0 ? 1 : 0, a == 1 ? 1 : 0, a == 2 ? 1 : 0);
    for (int s = 0; s < 2; ++s) {
      LocalBox gs, gr, ss, sr;
      for (int b = 0; b < 3; ++b) {
        Span full{0, view_.ex[b]};
        // Owned along b; at the domain's edge (no neighbour that way) the ghost
        // layers outside the domain count as this rank's too, so cells there
        // are summed and mirrored like any other.
        int nbl = dec.neighbour(b == 0 ? -1 : 0, b == 1 ? -1 : 0, b == 2 ? -1 : 0);
        int nbh = dec.neighbour(b == 0 ? 1 : 0, b == 1 ? 1 : 0, b == 2 ? 1 : 0);
        Span own{nbl == MPI_PROC_NULL ? 0 : G,
                 nbh == MPI_PROC_NULL ? view_.ex[b] : G + view_.hi[b] - view_.lo[b]};
        // gather: axes done before use their full range (ghosts filled), later ones owned.
        Span g = b < a ? full : (b > a ? own : Span{});
        // scatter: axes done before use the owned range (ghosts consumed), later ones full.
        Span c = b < a ? own : (b > a ? full : Span{});
        if (b == a) {
          g = s == 0 ? low_owned : high_owned;
          gs.lo[b] = g.lo, gs.hi[b] = g.hi;
          Span r = s == 0 ? low_ghost : high_ghost;
          gr.lo[b] = r.lo, gr.hi[b] = r.hi;
          Span cs = s == 0 ? low_ghost : high_ghost;
          ss.lo[b] = cs.lo, ss.hi[b] = cs.hi;
          Span cr = s == 0 ? low_owned : high_owned;
          sr.lo[b] = cr.lo, sr.hi[b] = cr.hi;
        } else {
          gs.lo[b] = gr.lo[b] = g.lo, gs.hi[b] = gr.hi[b] = g.hi;
          ss.lo[b] = sr.lo[b] = c.lo, ss.hi[b] = sr.hi[b] = c.hi;
        }
      }
      gx.send[s] = gs, gx.recv[s] = gr;
      sx.send[s] = ss, sx.recv[s] = sr;
    }
    gather_.push_back(gx);
    scatter_.push_back(sx);
  }
}

template <class T>
void Halo::exchange(Array<T>& field, const Exchange& e, bool add) {
  comm::Timed timed(comm::kHalo);
  // Sizes: what I send to side s is what that neighbour receives from its other side.
  MPI_Request req[4];
  int nreq = 0;
  for (int s = 0; s < 2; ++s) {
    if (e.peer[s] == MPI_PROC_NULL) continue;
    size_t bytes = sizeof(T) * e.send[s].count();
    dev_send_[s].resize(Index(bytes));
    pack_box(ex_, view_, field.data(), e.send[s], reinterpret_cast<T*>(dev_send_[s].data()));
    host_send_[s].resize(bytes);
    memory::copy(host_send_[s].data(), false, dev_send_[s].data(), dev_send_[s].on_device(), bytes);
    size_t rbytes = sizeof(T) * e.recv[s].count();
    host_recv_[s].resize(rbytes);
    MPI_Irecv(host_recv_[s].data(), int(rbytes), MPI_BYTE, e.peer[s], 100 + e.axis * 2 + (1 - s),
              comm_, &req[nreq++]);
    MPI_Isend(host_send_[s].data(), int(bytes), MPI_BYTE, e.peer[s], 100 + e.axis * 2 + s, comm_,
              &req[nreq++]);
  }
  MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE);
  for (int s = 0; s < 2; ++s) {
    if (e.peer[s] == MPI_PROC_NULL) continue;
    size_t rbytes = host_recv_[s].size();
    dev_recv_[s].resize(Index(rbytes));
    memory::copy(dev_recv_[s].data(), dev_recv_[s].on_device(), host_recv_[s].data(), false,
                 rbytes);
    unpack_box(ex_, view_, field.data(), e.recv[s], reinterpret_cast<const T*>(dev_recv_[s].data()),
               add);
  }
}

template <class T>
void Halo::gather(Array<T>& field) {
  for (const Exchange& e : gather_) exchange(field, e, false);
}

void Halo::scatter_add(Array<double>& field) {
  for (const Exchange& e : scatter_) exchange(field, e, true);
}

template void Halo::gather<double>(Array<double>&);
template void Halo::gather<int>(Array<int>&);
template void pack_box<double>(const Exec&, const GridView&, const double*, const LocalBox&,
                               double*);
template void unpack_box<double>(const Exec&, const GridView&, double*, const LocalBox&,
                                 const double*, bool);

}  // namespace floe
