#include "decomposition/halo.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <stdexcept>
#include <cstring>
#include <string>
#include <vector>

#if __has_include(<mpi-ext.h>)
#include <mpi-ext.h>
#endif

#include "decomposition/comm_clock.hpp"
#include "backend/for_each.hpp"

namespace floe {

bool mpi_takes_device_memory() {
  if (const char* f = std::getenv("FLOE_CUDA_AWARE")) return f[0] == '1';
#if defined(MPIX_CUDA_AWARE_SUPPORT) && MPIX_CUDA_AWARE_SUPPORT
  return MPIX_Query_cuda_support() == 1;
#else
  return false;
#endif
}

namespace {

/// Rounds up to this many bytes (sent and received together) go through the
/// pinned staging without copies; FLOE_HALO_MAPPED_BYTES sets it (0: never).
/// Measured (results/round_parts_NVIDIA_H200.md): mapped is 4-10 us a round
/// faster up to 512 KB each way and slower from 2 MB each way (the kernels'
/// reads across PCIe against the copy engine); the 64^3 dam break's rounds, to
/// 1.9 MB together, were fastest all mapped.
constexpr Index kMappedRoundBytes = Index(2) << 20;
Index mapped_round_bytes() {
  if (const char* f = std::getenv("FLOE_HALO_MAPPED_BYTES")) return Index(std::atoll(f));
  return kMappedRoundBytes;
}

/// Whether this rank has its GPU to itself: no other rank of its node is bound
/// to the same device (by UUID, so per-rank device masks count too). One answer
/// a process (every halo of a run has the same ranks on the same GPUs), asked
/// of the ranks of the first halo's communicator together that has more than
/// one (a halo of one rank has no rounds, and a test may make one on one rank).
bool alone_on_gpu(const Exec& ex, MPI_Comm comm) {
  static int answer = -1;
  if (answer >= 0) return answer == 1;
  int ranks = 1;
  MPI_Comm_size(comm, &ranks);
  if (ranks == 1) return false;
  MPI_Comm node;
  MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int n = 1;
  MPI_Comm_size(node, &n);
  std::array<unsigned char, 16> mine = device_uuid(ex);
  std::vector<unsigned char> all(mine.size() * n);
  MPI_Allgather(mine.data(), int(mine.size()), MPI_UNSIGNED_CHAR, all.data(), int(mine.size()),
                MPI_UNSIGNED_CHAR, node);
  MPI_Comm_free(&node);
  int same = 0;
  for (int r = 0; r < n; ++r)
    same += std::memcmp(all.data() + r * mine.size(), mine.data(), mine.size()) == 0;
  answer = same == 1 ? 1 : 0;
  return answer == 1;
}

/// Local index range along one axis.
struct Span {
  int lo, hi;
};

/// Layouts a halo keeps: the rounds of one step use about a dozen field sets.
constexpr size_t kLayouts = 32;

/// Tag of the direction d in {-1, 0, 1}^3: what a rank sends towards d its
/// neighbour receives from -d.
int direction_tag(int dx, int dy, int dz) {
  return 300 + (dx + 1) + 3 * (dy + 1) + 9 * (dz + 1);
}

/// What tells two HaloFields of one storage apart in a kept layout.
int key(const HaloField& f) {
  return 256 * int(f.centres) + 16 * f.bytes + f.wire;
}

/// The segment holding element e of a round (segments sorted by first, none empty).
FLOE_HD inline int segment_of(const HaloSegment* s, int n, Index e) {
  int lo = 0, hi = n - 1;
  while (lo < hi) {
    int mid = (lo + hi + 1) / 2;
    if (s[mid].first <= e)
      lo = mid;
    else
      hi = mid - 1;
  }
  return lo;
}

/// `cells` elements between a field (`stride` apart) and a buffer (adjacent),
/// out to the buffer (pack) or back, in the buffer's type W.
template <class T, class W>
void copy_strided(T* field, W* slot, int cells, Index stride, bool pack) {
  if (pack)
    for (int i = 0; i < cells; ++i) slot[i] = W(field[i * stride]);
  else
    for (int i = 0; i < cells; ++i) field[i * stride] = T(slot[i]);
}

/// One element between a field and a buffer slot, in the segment's wire size.
FLOE_HD inline void move_element(char* field, char* at, int bytes, int wire, bool pack, bool add) {
  if (bytes == 8 && wire == 4) {
    double* f = reinterpret_cast<double*>(field);
    float* b = reinterpret_cast<float*>(at);
    if (pack)
      *b = float(*f);
    else
      *f = add ? *f + double(*b) : double(*b);
  } else if (bytes == 8) {
    double* f = reinterpret_cast<double*>(field);
    double* b = reinterpret_cast<double*>(at);
    if (pack)
      *b = *f;
    else
      *f = add ? *f + *b : *b;
  } else if (wire == 1) {
    int* f = reinterpret_cast<int*>(field);
    unsigned char* b = reinterpret_cast<unsigned char*>(at);
    if (pack)
      *b = static_cast<unsigned char>(*f);
    else
      *f = int(*b);
  } else {
    int* f = reinterpret_cast<int*>(field);
    int* b = reinterpret_cast<int*>(at);
    if (pack)
      *b = *f;
    else
      *f = *b;
  }
}

/// move_segments on the CPU: row by row, the rows spread over the threads. A
/// row runs along the box's row_axis (x unless the box is one cell thick in
/// x), in the buffer's order. A kernel per element would find its segment and
/// divide its index into (i, j, k) for every value: on 2 ranks of the 64^3 dam
/// break that made p2g's one scatter round 14 ms.
void move_rows_on_host(const GridView& v, const HaloSegment* seg, int nseg, char* buf, bool pack,
                       bool add) {
  std::vector<Index> first(nseg + 1, 0);  // each segment's first row among all
  for (int s = 0; s < nseg; ++s) {
    const LocalBox& b = seg[s].box;
    int a = b.row_axis();
    first[s + 1] = first[s] + (b.hi[a] > b.lo[a] ? b.count() / (b.hi[a] - b.lo[a]) : 0);
  }
  const Index* f = first.data();
  host_for(first[nseg], [=](Index r) {
    int s = int(std::upper_bound(f, f + nseg + 1, r) - f) - 1;
    const HaloSegment& g = seg[s];
    const LocalBox& box = g.box;
    Index row = r - f[s];
    int a = box.row_axis(), cells = box.hi[a] - box.lo[a];
    Index stride = a == 0 ? 1 : (a == 1 ? Index(v.ex[0]) : Index(v.ex[0]) * v.ex[1]);
    Index start = box.field_index(v, row * cells);
    char* field = g.field + g.bytes * start;
    char* slot = buf + g.offset + g.wire * (row * cells);
    if (g.wire != g.bytes) {  // narrowed on the wire: marks gathered, doubles as floats
      if (g.wire == 4 && add) {
        double* to = reinterpret_cast<double*>(field);
        const float* from = reinterpret_cast<const float*>(slot);
        for (int i = 0; i < cells; ++i) to[i * stride] += double(from[i]);
      } else if (g.wire == 4) {
        copy_strided(reinterpret_cast<double*>(field), reinterpret_cast<float*>(slot), cells,
                     stride, pack);
      } else {
        copy_strided(reinterpret_cast<int*>(field), reinterpret_cast<unsigned char*>(slot), cells,
                     stride, pack);
      }
    } else if (stride == 1 && !add) {
      if (pack)
        std::memcpy(slot, field, size_t(g.bytes) * cells);
      else
        std::memcpy(field, slot, size_t(g.bytes) * cells);
    } else if (add) {  // scatter_add: doubles
      double* to = reinterpret_cast<double*>(field);
      const double* from = reinterpret_cast<const double*>(slot);
      for (int i = 0; i < cells; ++i) to[i * stride] += from[i];
    } else if (g.bytes == 8) {
      copy_strided(reinterpret_cast<double*>(field), reinterpret_cast<double*>(slot), cells, stride,
                   pack);
    } else {
      copy_strided(reinterpret_cast<int*>(field), reinterpret_cast<int*>(slot), cells, stride,
                   pack);
    }
  });
}

/// Moves every element of the segments between the fields and the buffer:
/// out (pack) or in (unpack, adding where asked: doubles, sent whole or as floats).
void move_segments(const Exec& ex, const GridView& v, const HaloSegment* seg, int nseg,
                   Index elements, char* buf, bool pack, bool add) {
  if (!ex.on_device()) return move_rows_on_host(v, seg, nseg, buf, pack, add);
  parallel_for(
      ex, elements, FLOE_LAMBDA(Index e) {
        const HaloSegment& s = seg[segment_of(seg, nseg, e)];
        Index l = e - s.first;
        move_element(s.field + s.bytes * s.box.field_index(v, l), buf + s.offset + s.wire * l,
                     s.bytes, s.wire, pack, add);
      });
}

}  // namespace

Halo::Halo(const Exec& ex, const Decomposition& dec, const GridView& view)
    : Halo(ex, dec, view, kGhost, true) {}

Halo Halo::faces(const Exec& ex, const Decomposition& dec, const GridView& view, int ghost) {
  return Halo(ex, dec, view, ghost, false);
}

Halo::Halo(const Exec& ex, const Decomposition& dec, const GridView& view, int ghost, bool deep)
    : ex_(ex), comm_(dec.comm), clock_(dec.clock), view_(view) {
  dev_send_.bind(ex);
  dev_recv_.bind(ex);
  staged_ = ex.on_device() && !mpi_takes_device_memory();
  mapped_bytes_ = mapped_round_bytes();
  // Staged rounds signal through pinned numbers instead of synchronizing the
  // device where the rank has its GPU to itself, unless FLOE_HALO_TRIGGERED (0
  // or 1) says. Measured on an H200 (runs/bench/results/
  // round_parts_triggered_NVIDIA_H200.md, triggered_*.md): a 1 KB round of one
  // process alone on the GPU 15.4 us against 20.1 synchronized; two ranks
  // sharing it under MPS the same step either way; without MPS a rank's waiting
  // kernel holds the time slice the other rank's pack needs (on an H100 the 64^3
  // dam break 125.9 against 54.5 ms a step, results/halo_path_NVIDIA_H100.md), so
  // ranks that share a GPU synchronize. One rank a GPU in a run: not measured.
  const char* forced = std::getenv("FLOE_HALO_TRIGGERED");
  triggered_by_env_ = forced != nullptr;
  if (staged_) set_triggered(forced ? std::atoi(forced) == 1 : alone_on_gpu(ex, comm_));
  build(dec, ghost, deep);
}

std::string Halo::path() const {
  if (!staged_) return ex_.on_device() ? "from device memory (CUDA-aware MPI)" : "from host memory";
  std::string p = triggered_ ? "staged through the host, signalled" :
                               "staged through the host, synchronized";
  if (triggered_by_env_) return p + " (FLOE_HALO_TRIGGERED)";
  return p + (triggered_ ? " (a GPU to itself)" : " (a shared GPU)");
}

void Halo::set_triggered(bool on) {
  triggered_ = on && staged_ && ex_.on_device();
  if (!triggered_ || flags_.size() > 0) return;
  auto* f = reinterpret_cast<std::uint64_t*>(flags_.reserve(2 * sizeof(std::uint64_t)));
  f[0] = f[1] = seq_ = 0;
  triggered_ = flags_.pinned();  // the device writes and reads them
}

/// The plans: gather and scatter over the grid's kGhost layers (deep), and the
/// face plan over `ghost` layers.
void Halo::build(const Decomposition& dec, int ghost, bool deep) {
  const int G = kGhost;
  Span own[3], low_ghost[3], high_ghost[3], low_owned[3], high_owned[3];
  for (int a = 0; a < 3; ++a) {
    int n = view_.hi[a] - view_.lo[a];
    int step[3] = {0, 0, 0};
    step[a] = -1;
    bool low = dec.neighbour(step[0], step[1], step[2]) != MPI_PROC_NULL;
    step[a] = 1;
    bool high = dec.neighbour(step[0], step[1], step[2]) != MPI_PROC_NULL;
    // Owned along a; at the domain's edge (no neighbour that way) the ghost
    // layers outside the domain count as this rank's too, so cells there are
    // summed and mirrored like any other. Neighbours that share this rank's
    // place on axis a share this span.
    own[a] = {low ? G : 0, high ? G + n : view_.ex[a]};
    // Low ghost [0, G), high ghost [G + n, G + n + G + 1): what they mirror of
    // the neighbours' owned cells.
    low_ghost[a] = {0, G}, high_ghost[a] = {G + n, view_.ex[a]};
    low_owned[a] = {G, 2 * G + 1}, high_owned[a] = {n, G + n};
  }
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        int d[3] = {dx, dy, dz};
        int peer = dec.neighbour(dx, dy, dz);
        if ((dx == 0 && dy == 0 && dz == 0) || peer == MPI_PROC_NULL) continue;
        Link g, s, f, near;
        for (int a = 0; a < 3; ++a) g.dir[a] = s.dir[a] = f.dir[a] = near.dir[a] = d[a];
        g.peer = s.peer = f.peer = near.peer = peer;
        g.send_tag = s.send_tag = f.send_tag = near.send_tag = direction_tag(dx, dy, dz);
        g.recv_tag = s.recv_tag = f.recv_tag = near.recv_tag = direction_tag(-dx, -dy, -dz);
        int faces = (dx != 0) + (dy != 0) + (dz != 0);
        for (int a = 0; a < 3; ++a) {
          const int n = view_.hi[a] - view_.lo[a];
          Span gs = own[a], gr = own[a], ss = own[a], sr = own[a];
          Span fs{ghost, ghost + view_.hi[a] - view_.lo[a]}, fr = fs;
          if (d[a] < 0) gs = low_owned[a], gr = low_ghost[a], ss = low_ghost[a], sr = low_owned[a];
          if (d[a] > 0)
            gs = high_owned[a], gr = high_ghost[a], ss = high_ghost[a], sr = high_owned[a];
          if (d[a] < 0) fs = {ghost, ghost + 1}, fr = {ghost - 1, ghost};
          if (d[a] > 0) fs = {fs.hi - 1, fs.hi}, fr = {fr.hi, fr.hi + 1};
          // The near scatter: the ghost layer next to the box, into the owned
          // layer it mirrors (along an axis with no step, the span the deep
          // scatter takes).
          Span ns = own[a], nr = own[a];
          if (d[a] < 0) ns = {G - 1, G}, nr = {G, G + 1};
          if (d[a] > 0) ns = {G + n, G + n + 1}, nr = {G + n - 1, G + n};
          near.send.lo[a] = ns.lo, near.send.hi[a] = ns.hi;
          near.recv.lo[a] = nr.lo, near.recv.hi[a] = nr.hi;
          g.send.lo[a] = gs.lo, g.send.hi[a] = gs.hi, g.recv.lo[a] = gr.lo, g.recv.hi[a] = gr.hi;
          s.send.lo[a] = ss.lo, s.send.hi[a] = ss.hi, s.recv.lo[a] = sr.lo, s.recv.hi[a] = sr.hi;
          f.send.lo[a] = fs.lo, f.send.hi[a] = fs.hi, f.recv.lo[a] = fr.lo, f.recv.hi[a] = fr.hi;
        }
        // The near gather is the near scatter turned round: the owned layer
        // beside the face out, the ghost layer beside it in.
        Link gn = near;
        std::swap(gn.send, gn.recv);
        if (deep) {
          gather_.push_back(g), scatter_.push_back(s);
          scatter_near_.push_back(near), gather_near_.push_back(gn);
        }
        if (faces == 1) faces_.push_back(f);
      }
}

const Halo::Layout& Halo::layout(Plan plan, std::initializer_list<HaloField> fields) {
  for (const Layout& l : layouts_) {
    bool same = l.plan == plan && l.fields.size() == fields.size();
    size_t i = 0;
    for (const HaloField& f : fields)
      same = same && l.fields[i].first == f.data && l.fields[i].second == key(f), ++i;
    if (same) return l;
  }
  // A field reallocated makes a new layout; the oldest goes.
  if (layouts_.size() >= kLayouts) layouts_.erase(layouts_.begin());
  const std::vector<Link>& to = links(plan);
  Layout l;
  l.plan = plan;
  for (const HaloField& f : fields) l.fields.emplace_back(f.data, key(f));
  std::vector<HaloSegment> seg;
  for (int side = 0; side < 2; ++side) {
    std::vector<Index>& at = side == 0 ? l.send_at : l.recv_at;
    for (const Link& k : to) {
      at.push_back(l.bytes[side]);
      for (const HaloField& f : fields) {
        LocalBox box = side == 0 ? k.send : k.recv;
        // A cell field's deep gather: kGhost layers to the low neighbour,
        // whose high ghost layers they fill (the low side's count).
        if (plan == kGather && f.centres)
          for (int a = 0; a < 3; ++a)
            if ((side == 0 && k.dir[a] < 0) || (side == 1 && k.dir[a] > 0))
              box.hi[a] = box.lo[a] + kGhost;
        Index n = box.count();
        if (n == 0) continue;
        seg.push_back({l.elements[side], n, l.bytes[side], box, f.data, f.bytes, f.wire});
        l.elements[side] += n;
        l.bytes[side] += (n * f.wire + 7) / 8 * 8;
      }
    }
    at.push_back(l.bytes[side]);
    if (side == 0) l.nsend = int(seg.size());
  }
  l.nseg = int(seg.size());
  l.segments = Array<HaloSegment>(ex_, 0);
  l.segments.from_host(seg);
  layouts_.push_back(std::move(l));
  return layouts_.back();
}

void Halo::round(Plan plan, std::initializer_list<HaloField> fields, bool add) {
  start(plan, fields, add, true);
  finish();
}

void Halo::start(Plan plan, std::initializer_list<HaloField> fields, bool add, bool queued) {
  if (pending_) throw std::logic_error("Halo: a round started before the last one finished");
  const std::vector<Link>& to = links(plan);
  if (to.empty() || fields.size() == 0) return;
  comm::Timed timed(clock_.get(), comm::kHalo, false);  // finish counts the round
  const Layout& l = layout(plan, fields);
  if (clock_) clock_->halo_bytes += l.bytes[0], clock_->halo_messages += Index(to.size());
  if (staged_) {
    // Growing frees the old staging, which the last round's unpack may still read.
    if (size_t(l.bytes[0]) > host_send_.size() || size_t(l.bytes[1]) > host_recv_.size())
      synchronize(ex_);
    host_send_.reserve(l.bytes[0]), host_recv_.reserve(l.bytes[1]);
  }
  // A small round's kernels read and write the pinned staging themselves: two
  // queued copies fewer (runs/bench/round_parts.cu measures both ways).
  const bool mapped = staged_ && host_send_.pinned() && host_recv_.pinned() &&
                      l.bytes[0] + l.bytes[1] <= mapped_bytes_;
  if (!mapped) {
    dev_send_.resize(l.bytes[0]);
    dev_recv_.resize(l.bytes[1]);
  }
  char* send = staged_ ? host_send_.data() : dev_send_.data();  // what MPI reads and writes
  char* recv = staged_ ? host_recv_.data() : dev_recv_.data();
  move_segments(ex_, view_, l.segments.data(), l.nsend, l.elements[0],
                mapped ? send : dev_send_.data(), true, false);
  if (staged_ && !mapped)
    memory::copy_async(send, false, dev_send_.data(), dev_send_.on_device(), l.bytes[0]);
  pending_queued_ = false;
  if (triggered_ && staged_) {
    // MPI reads what the pack (and the copy after it) wrote once the stream
    // says so; a whole round queues its unpack behind the host's answer first,
    // so that nothing is launched after MPI and the device is never drained.
    volatile std::uint64_t* flag = reinterpret_cast<std::uint64_t*>(flags_.data());
    signal_host(ex_, flag, ++seq_);
    if (queued) {
      wait_for_host(ex_, flag + 1, seq_);
      unpack(l, mapped, add);
      pending_queued_ = true;
    }
    wait_for_stream(ex_, flag, seq_);
  } else {
    synchronize(ex_);  // MPI reads what the pack kernel (and the copy after it) wrote
  }
  requests_.assign(2 * to.size(), MPI_REQUEST_NULL);
  for (size_t k = 0; k < to.size(); ++k)
    MPI_Irecv(recv + l.recv_at[k], int(l.recv_at[k + 1] - l.recv_at[k]), MPI_BYTE, to[k].peer,
              to[k].recv_tag, comm_, &requests_[k]);
  for (size_t k = 0; k < to.size(); ++k)
    MPI_Isend(send + l.send_at[k], int(l.send_at[k + 1] - l.send_at[k]), MPI_BYTE, to[k].peer,
              to[k].send_tag, comm_, &requests_[to.size() + k]);
  pending_ = &l;
  pending_add_ = add;
  pending_mapped_ = mapped;
}

void Halo::finish() {
  if (!pending_) return;
  comm::Timed timed(clock_.get(), comm::kHalo);  // the round counts once, here
  const Layout& l = *pending_;
  pending_ = nullptr;
  MPI_Waitall(int(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
  if (pending_queued_)
    signal_stream(reinterpret_cast<std::uint64_t*>(flags_.data()) + 1, seq_);
  else
    unpack(l, pending_mapped_, pending_add_);
}

void Halo::unpack(const Layout& l, bool mapped, bool add) {
  // The copy in and the unpack queue behind each other on the launch stream;
  // the next round's synchronize (or signal) comes before MPI writes the
  // staging again.
  char* recv = dev_recv_.data();
  if (mapped)
    recv = host_recv_.data();
  else if (staged_)
    memory::copy_async(dev_recv_.data(), dev_recv_.on_device(), host_recv_.data(), false,
                       l.bytes[1]);
  move_segments(ex_, view_, l.segments.data() + l.nsend, l.nseg - l.nsend, l.elements[1], recv,
                false, add);
}

void Halo::gather(std::initializer_list<HaloField> fields) {
  round(kGather, fields, false);
}

namespace {
/// Sums travel as doubles, or as floats (each contribution rounded, the owner's own exact).
void check_sums(std::initializer_list<HaloField> fields, const char* what) {
  for (const HaloField& f : fields)
    if (f.bytes != 8 || (f.wire != 8 && f.wire != 4))
      throw std::logic_error(std::string("Halo::") + what + ": doubles only");
}
}  // namespace

void Halo::scatter_add(std::initializer_list<HaloField> fields) {
  check_sums(fields, "scatter_add");
  round(kScatter, fields, true);
}

void Halo::scatter_add_near(std::initializer_list<HaloField> fields) {
  check_sums(fields, "scatter_add_near");
  round(kScatterNear, fields, true);
}

void Halo::gather_near(std::initializer_list<HaloField> fields) {
  round(kGatherNear, fields, false);
}

void Halo::gather_faces(std::initializer_list<HaloField> fields) {
  round(kFaces, fields, false);
}

void Halo::start_faces(std::initializer_list<HaloField> fields) {
  start(kFaces, fields, false);
}

}  // namespace floe
